// A rendered frame as a QImage: the same 8-bit sRGB encoding as the PNG the
// engine writes (io/image_io.h), through a table so that converting a
// 512 x 512 frame on the GUI thread costs a millisecond, not a pow per channel.
#pragma once

#include <QImage>

#include "render/image.h"

namespace hgrid::studio {

QImage toQImage(const Image& image);

}  // namespace hgrid::studio
