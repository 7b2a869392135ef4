#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <numeric>

#include "ui/panels/panels.hpp"

namespace prism3d::ui {

std::vector<int> image_order(const train::Snapshot& snap, const std::map<std::string, ViewScore>& scores, ImageSort key,
                             bool ascending) {
  const int n = int(snap.trajectories.size());
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  auto score = [&](int k) -> const ViewScore* {
    auto it = scores.find(snap.trajectories[k].name);
    return it == scores.end() ? nullptr : &it->second;
  };
  // Views without a score go last whichever the direction; ties keep the view order.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (key == ImageSort::kPsnr || key == ImageSort::kSsim) {
      const ViewScore *sa = score(a), *sb = score(b);
      if (!sa || !sb) return sa && !sb;
      const double va = key == ImageSort::kPsnr ? sa->psnr : sa->ssim,
                   vb = key == ImageSort::kPsnr ? sb->psnr : sb->ssim;
      return ascending ? va < vb : va > vb;
    }
    if (key == ImageSort::kName) {
      const auto &na = snap.trajectories[a].name, &nb = snap.trajectories[b].name;
      return ascending ? na < nb : nb < na;
    }
    if (key == ImageSort::kLoss) {
      const float la = snap.trajectories[a].last_loss, lb = snap.trajectories[b].last_loss;
      return ascending ? la < lb : la > lb;
    }
    return ascending ? a < b : a > b;
  });
  return order;
}

void draw_loss_table(const train::Snapshot& snap, const std::map<std::string, ViewScore>& scores, StudioState& state) {
  if (snap.trajectories.empty()) {
    ImGui::TextDisabled("no training views");
    state.image_order.clear();
    return;
  }
  // A finished run's losses say little (the last one seen): its scores replace them, in a
  // separate table, so it starts sorted by PSNR, worst first.
  const bool scored = !scores.empty();
  const float s = ui_scale();
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_Borders | ImGuiTableFlags_ScrollY |
                                ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_Sortable;
  if (!ImGui::BeginTable(scored ? "per_image_scores" : "per_image_loss", scored ? 4 : 3, flags)) return;
  ImGui::TableSetupScrollFreeze(0, 1);
  const float number_w = ImGui::CalcTextSize("00.00").x + 2 * s;
  ImGui::TableSetupColumn("#", ImGuiTableColumnFlags_WidthFixed | (scored ? 0 : ImGuiTableColumnFlags_DefaultSort),
                          18 * s, ImGuiID(ImageSort::kIndex));
  ImGui::TableSetupColumn("image", ImGuiTableColumnFlags_WidthStretch, 0, ImGuiID(ImageSort::kName));
  if (scored) {
    ImGui::TableSetupColumn("PSNR",
                            ImGuiTableColumnFlags_WidthFixed | ImGuiTableColumnFlags_DefaultSort |
                                ImGuiTableColumnFlags_PreferSortAscending,
                            number_w, ImGuiID(ImageSort::kPsnr));
    ImGui::TableSetupColumn("SSIM", ImGuiTableColumnFlags_WidthFixed, number_w, ImGuiID(ImageSort::kSsim));
  } else {
    ImGui::TableSetupColumn("loss", ImGuiTableColumnFlags_WidthFixed, 48 * s, ImGuiID(ImageSort::kLoss));
  }
  ImGui::TableHeadersRow();
  ImageSort key = scored ? ImageSort::kPsnr : ImageSort::kIndex;
  bool ascending = true;
  if (const ImGuiTableSortSpecs* specs = ImGui::TableGetSortSpecs(); specs && specs->SpecsCount > 0) {
    key = ImageSort(specs->Specs[0].ColumnUserID);
    ascending = specs->Specs[0].SortDirection != ImGuiSortDirection_Descending;
  }
  state.image_order = image_order(snap, scores, key, ascending);
  for (int k : state.image_order) {
    const auto& tr = snap.trajectories[k];
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    char id[16];
    std::snprintf(id, sizeof id, "%d", k);
    if (ImGui::Selectable(id, state.selected_image == k, ImGuiSelectableFlags_SpanAllColumns)) state.selected_image = k;
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(tr.name.c_str());
    if (!scored) {
      ImGui::TableNextColumn();
      ImGui::Text("%.4f", tr.last_loss);
      continue;
    }
    auto it = scores.find(tr.name);
    ImGui::TableNextColumn();
    if (it != scores.end())
      ImGui::Text("%.2f", it->second.psnr);
    else
      ImGui::TextDisabled("-");
    ImGui::TableNextColumn();
    if (it != scores.end())
      ImGui::Text("%.3f", it->second.ssim);
    else
      ImGui::TextDisabled("-");
  }
  ImGui::EndTable();
}

}  // namespace prism3d::ui
