#pragma once
// Which image pairs get dense flow: name order plus longer baselines for sequences, or a cheap
// global similarity of tiny thumbnails for unordered photo sets.
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

namespace prism3d::sfm {

// Pairs (k, k+d) for every d in offsets (e.g. 1, 2, 4).
std::vector<std::pair<int, int>> sequential_pairs(int count, const std::vector<int>& offsets);

// Similarity of every pair of images: the best normalised cross-correlation of 32x24 grey
// thumbnails over small shifts (so a translated view still matches). Symmetric, diagonal 1.
cv::Mat thumbnail_similarity(const std::vector<cv::Mat>& grey);

// Each image joined to its `neighbours` most similar images, plus a maximum spanning tree so the
// graph is connected.
std::vector<std::pair<int, int>> similarity_pairs(const cv::Mat& similarity, int neighbours);

}  // namespace prism3d::sfm
