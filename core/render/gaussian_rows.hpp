#pragma once
// Row operations on the SoA Gaussians: the one place that knows the parameter set (every
// attribute array and its width). Strategies, edits, the studio and exports all use these.
// Where g tracks ids (Gaussians::has_ids), they keep them one per row: moved and removed rows
// take their ids along, copies get new ones.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/render/gaussians.hpp"

namespace prism3d::render {

// Appends copies of rows src[k] (in order) at the end (new ids).
void append_gaussian_rows(Gaussians& g, std::span<const std::size_t> src);
// Copies every attribute of row src[k] onto row dst[k] (dst[k] becomes a new Gaussian: new id).
void copy_gaussian_rows(Gaussians& g, std::span<const std::size_t> src, std::span<const std::size_t> dst);
// Removes the rows whose mask entry is non-zero, keeping the order of the others.
void remove_gaussian_rows(Gaussians& g, std::span<const std::uint8_t> remove);
// Moves the rows whose mask entry is non-zero out of g, in order, and returns them.
Gaussians take_gaussian_rows(Gaussians& g, std::span<const std::uint8_t> take);
// Appends every row of src at the end of g, with src's ids when it has them (an undo puts the
// same Gaussians back), else new ones.
void append_gaussians(Gaussians& g, const Gaussians& src);
// A new set holding rows[k] of g (in order, with their ids). A g whose sh_rest is not full size (a partial
// model) gives zero higher SH coefficients.
Gaussians select_gaussian_rows(const Gaussians& g, std::span<const std::size_t> rows);
// The rows whose mask entry is zero, in order (what an edit keeps).
Gaussians select_unmasked_rows(const Gaussians& g, std::span<const std::uint8_t> drop);

// Gives every row a new id (next_id, next_id + 1, ...): the start of tracking.
void assign_gaussian_ids(Gaussians& g);
// The ids of the rows whose mask entry is non-zero, in row order (g must have ids).
std::vector<std::uint64_t> ids_of_rows(const Gaussians& g, std::span<const std::uint8_t> rows);
// [N] mask: 1 where the row's id is in `ids` (ids g does not hold are ignored; g must have ids).
std::vector<std::uint8_t> rows_with_ids(const Gaussians& g, std::span<const std::uint64_t> ids);

}  // namespace prism3d::render
