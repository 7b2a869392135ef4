#pragma once
// Row operations on the SoA Gaussians: the one place that knows the parameter set (every
// attribute array and its width). Strategies, edits, the studio and exports all use these.
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/render/gaussians.hpp"

namespace prism3d::render {

// Appends copies of rows src[k] (in order) at the end.
void append_gaussian_rows(Gaussians& g, std::span<const std::size_t> src);
// Copies every attribute of row src[k] onto row dst[k].
void copy_gaussian_rows(Gaussians& g, std::span<const std::size_t> src, std::span<const std::size_t> dst);
// Removes the rows whose mask entry is non-zero, keeping the order of the others.
void remove_gaussian_rows(Gaussians& g, std::span<const std::uint8_t> remove);
// Moves the rows whose mask entry is non-zero out of g, in order, and returns them.
Gaussians take_gaussian_rows(Gaussians& g, std::span<const std::uint8_t> take);
// Appends every row of src at the end of g.
void append_gaussians(Gaussians& g, const Gaussians& src);
// A new set holding rows[k] of g (in order). A g whose sh_rest is not full size (a partial
// model) gives zero higher SH coefficients.
Gaussians select_gaussian_rows(const Gaussians& g, std::span<const std::size_t> rows);
// The rows whose mask entry is zero, in order (what an edit keeps).
Gaussians select_unmasked_rows(const Gaussians& g, std::span<const std::uint8_t> drop);

}  // namespace prism3d::render
