#pragma once
// Anchor tables of the sequential colormaps (colormap_tables.cpp): 33 entries,
// index k is entry min(8k, 255) of the published 256-entry table.
#include "render/colormap.h"

namespace hopperflow::render::tables {
extern const Rgb viridis[33], magma[33], inferno[33], plasma[33], cividis[33];
}
