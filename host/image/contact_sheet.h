// Contact sheets: several linear images side by side in a grid, each with a text label under it (used by the
// normal-weighting comparison tool; not part of docs/FORMAT.md).
#pragma once
#include <string>
#include <vector>

#include "image/image.h"

namespace phongcl {

enum class LabelFont {
  automatic,  // a system TrueType font through OIIO's render_text (DejaVu Sans, Liberation Sans, FreeSans, OIIO's
              // default), else the built-in bitmap font
  builtin,    // always the built-in 5x7 ASCII bitmap font (drawn at 2x): the same pixels on every machine
};

// Tiles in row-major order, `columns` per row (clamped to [1, tiles.size()]). Every cell is as wide as the widest
// tile and as high as the highest, plus a label band; a smaller tile sits centred at the top of its cell. The
// background is black and labels are white, centred under their tile and clipped to their cell. labels may be
// shorter than tiles (missing labels are blank). Characters outside printable ASCII draw as '?' in the built-in
// font. tiles must not be empty (PHONGCL_CHECK).
Image contact_sheet(const std::vector<Image>& tiles, const std::vector<std::string>& labels, int columns,
                    LabelFont font = LabelFont::automatic);

// Height in pixels of the label band under each tile.
inline constexpr int contact_sheet_label_height = 20;

}  // namespace phongcl
