#pragma once
// RGBA8 -> YUV 4:2:0, BT.709 matrix, limited ("tv") range, the format the
// movies are tagged with. Chroma is sited as H.264/MPEG-2 decoders assume by
// default (left: co-sited with the even luma columns, midway between two luma
// rows): a [1 2 1]/4 filter along x times a [1 1]/2 average along y.
// Integer arithmetic (15-bit coefficients): the same bytes on every machine.
//
//   rgba_to_yuv420(img.pixels.data(), 4 * img.width, img.width, img.height,
//                  {frame->data[0], frame->data[1], frame->data[2]},
//                  {frame->linesize[0], frame->linesize[1], frame->linesize[2]});
#include <array>
#include <cstddef>
#include <cstdint>

namespace hopperflow::render {

// width and height even; alpha is ignored (frames are opaque).
void rgba_to_yuv420(const std::uint8_t* rgba, std::ptrdiff_t stride, int width, int height,
                    const std::array<std::uint8_t*, 3>& planes, const std::array<int, 3>& linesize);

}  // namespace hopperflow::render
