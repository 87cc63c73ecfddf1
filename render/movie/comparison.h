#pragma once
// The comparison movie of a sweep: the runs' hoppers side by side (sorted by
// opening), synchronised in simulation time, disks coloured by collision
// frequency on one colour scale for all of them (the union of the runs'
// ranges by the rule of run_colors.h), each panel labelled with its opening A
// and its flow speed v_flow accumulated from the analysis discard up to the
// frame's time.
//
//   std::vector<io::RunReader> runs = ...;
//   render::MovieOptions opt;            // size, fps, frames per time, codec, collision window, colormap
//   opt.output = "sweep.mp4";
//   render::MovieReport rep = render::render_comparison(runs, opt);
#include <vector>

#include "io/run_reader.h"
#include "render/movie/movie.h"

namespace hopperflow::render {

// Throws hopperflow::Error if there are no runs or their stored positions
// share no time.
MovieReport render_comparison(const std::vector<const io::RunReader*>& runs, const MovieOptions& options,
                              const std::function<void(std::int64_t, std::int64_t)>& progress = {});

}  // namespace hopperflow::render
