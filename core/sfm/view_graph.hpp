#pragma once
// Which image pairs get dense flow: name order plus longer baselines for sequences, or a cheap
// global similarity of tiny thumbnails for unordered photo sets.
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

namespace prism3d::sfm {

// Pairs (k, k+d) for every d in offsets (e.g. 1, 2, 4); with wrap also (k, (k+d) mod count), for
// a path that comes back to its start (orbits): such pairs are dropped later if their flow is
// inconsistent.
std::vector<std::pair<int, int>> sequential_pairs(int count, const std::vector<int>& offsets, bool wrap = false);

// Similarity of every pair of images: the best normalised cross-correlation of ~48 px wide grey
// thumbnails over every shift that keeps a third of the image overlapping (views a third of
// the image apart still match). Symmetric, diagonal 1.
cv::Mat thumbnail_similarity(const std::vector<cv::Mat>& grey);

// Each image joined to its `neighbours` most similar images (those at least min_similarity),
// plus (spanning_tree) a maximum spanning tree so the graph is connected.
std::vector<std::pair<int, int>> similarity_pairs(const cv::Mat& similarity, int neighbours, bool spanning_tree = true,
                                                  double min_similarity = -1.0);

}  // namespace prism3d::sfm
