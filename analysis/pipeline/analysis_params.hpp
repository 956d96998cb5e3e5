#pragma once
// The parameters of `jamscope analyse` and the one registry of their keys.
//
// AnalysisParams is the jamming pipeline's parameters (analysis/jamming) plus the
// layer's (analysis/layer) and the jam-layer link's (analysis/jam_layer), which the
// analyse pipeline runs beside it. Every tunable value has one entry in the registry:
// its dotted key (summary.json's "parameters" section and the TOML config), its
// command-line flag, its type, its help and what the data decide when it is unset. The
// echo, the config reader, the key check and the CLI's options are all generated from
// that entry, so none of them can drift from the others.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "analysis/jam_layer/jam_layer_correlation.hpp"
#include "analysis/jamming/jamming_analysis.hpp"
#include "analysis/layer/layer_analysis.hpp"

namespace jam::pipeline {

struct AnalysisParams : jamming::JammingParams {
  layer::LayerParams layer;
  jam_layer::CorrelationParams correlation;
};

enum class ParamKind { number, integer, boolean, choice };

struct ParamSpec {
  std::string key;   // "events.baseline_span"
  std::string flag;  // "--baseline-span"
  ParamKind kind = ParamKind::number;
  std::string help;
  // The default as summary.json echoes it; null when the data decide it (`derived` says how).
  nlohmann::json default_value;
  std::string derived;
  std::vector<std::string> choices;  // ParamKind::choice: the accepted words
  bool optional = false;             // null is accepted and restores the data-derived default
};

// Every parameter, in the order of the echo.
const std::vector<ParamSpec>& parameter_specs();

// A command-line word as the JSON value of the spec's kind ("2e-3" -> 0.002); throws
// std::invalid_argument "expected a number, got 'x'" otherwise.
nlohmann::json parameter_value(const ParamSpec& spec, const std::string& text);

// The parameters as summary.json echoes them: {"signal", "events": {...}, ...};
// optional values that the data decide are null.
nlohmann::json parameters_json(const AnalysisParams& params);

// Sets the keys present in `j` (the layout of parameters_json; null resets an optional
// value to its data-derived default). Throws jam::ConfigError "<source>: <key>:
// <problem>" for an unknown key, a value of the wrong type, or one that check_params
// rejects. Does not touch require_signal.
void apply_parameters(AnalysisParams& params, const nlohmann::json& j, const std::string& source);

// jamming::check_params and the layer's and correlation's rules, as "<key>: <problem>".
std::vector<std::string> check_params(const AnalysisParams& params);

// j at a dotted key, creating objects on the way; find_path: nullptr when absent.
nlohmann::json& at_path(nlohmann::json& j, const std::string& key);
const nlohmann::json* find_path(const nlohmann::json& j, const std::string& key);

}  // namespace jam::pipeline
