#include <imgui.h>

#include "ui/panels/panels.hpp"

namespace prism3d::ui {

void draw_loss_table(const train::Snapshot& snap, StudioState& state) {
  if (snap.trajectories.empty()) {
    ImGui::TextDisabled("no training views");
    return;
  }
  const ImGuiTableFlags flags =
      ImGuiTableFlags_RowBg | ImGuiTableFlags_Borders | ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingFixedFit;
  if (!ImGui::BeginTable("per_image_loss", 3, flags)) return;
  ImGui::TableSetupScrollFreeze(0, 1);
  ImGui::TableSetupColumn("#", ImGuiTableColumnFlags_WidthFixed, 18);
  ImGui::TableSetupColumn("image", ImGuiTableColumnFlags_WidthStretch);
  ImGui::TableSetupColumn("loss", ImGuiTableColumnFlags_WidthFixed, 48);
  ImGui::TableHeadersRow();
  for (int k = 0; k < int(snap.trajectories.size()); ++k) {
    const auto& tr = snap.trajectories[k];
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    char id[16];
    std::snprintf(id, sizeof id, "%d", k);
    if (ImGui::Selectable(id, state.selected_image == k, ImGuiSelectableFlags_SpanAllColumns)) state.selected_image = k;
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(tr.name.c_str());
    ImGui::TableNextColumn();
    ImGui::Text("%.4f", tr.last_loss);
  }
  ImGui::EndTable();
}

}  // namespace prism3d::ui
