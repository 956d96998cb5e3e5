#pragma once
// The layer's figures: the top view coloured by diameter with a colour bar
// in um (paper Fig. 2) and the empty-patch map with the empty-fraction
// profile. Lengths in mm and diameters in um on the labels; the data stay SI.
#include <initializer_list>
#include <string>
#include <utility>

#include "analysis/layer/layer_analysis.hpp"
#include "analysis/plot/figure.hpp"

namespace jam::layer {

plot::Figure layer_figure(const LayerAnalysis& a, const std::string& title, int width = 1400);
plot::Figure patches_figure(const LayerAnalysis& a, const std::string& title, int width = 1400);
// The layer-quality measures: the packing-fraction field with its colour bar, the mean
// surface height and effective depth along x, and d50 along x. std::invalid_argument when
// `a` has no measures.
plot::Figure quality_figure(const LayerAnalysis& a, const std::string& title, int width = 1400);

// The panels other figures stack with the layer (the jam strip of analysis/jam_layer).
// The plot area's width in a figure `figure_width` px wide (the rest holds the labels).
int plot_width_of(int figure_width);
// The top view's picture size at about plot_width px wide, keeping the region's aspect.
std::pair<int, int> picture_size(const Region& r, int plot_width);
// A figure's height for panels whose plot areas are these many pixels high.
int figure_height(std::initializer_list<int> plot_heights, bool title);
// The top view coloured by diameter (grey: the empty base) as the picture of `ax`.
void add_layer_picture(plot::Axes& ax, const LayerAnalysis& a, int plot_width);

}  // namespace jam::layer
