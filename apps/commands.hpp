#pragma once
// Each subcommand registers itself on the CLI11 app; main() only dispatches.
#include <CLI/CLI.hpp>

namespace jam::app {

void add_simulate_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_analyse_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_study_command(CLI::App& app);
void add_import_command(CLI::App& app);
void add_pool_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_layer_image_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_repose_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);

}  // namespace jam::app
