#include "app/gui/theme.h"

#include <imgui.h>

#include <filesystem>
#include <system_error>

namespace fs::gui {

void apply_theme(float font_px) {
    ImGuiIO& io = ImGui::GetIO();
    for (const char* path : {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                             "/usr/share/fonts/TTF/DejaVuSans.ttf"}) {
        std::error_code ec;
        if (std::filesystem::exists(path, ec) && io.Fonts->AddFontFromFileTTF(path, font_px)) break;
    }
    if (io.Fonts->Fonts.empty()) io.Fonts->AddFontDefault();

    ImGui::StyleColorsDark();
    ImGuiStyle& s = ImGui::GetStyle();
    s.WindowRounding = 0.0f;
    s.ChildRounding = 3.0f;
    s.FrameRounding = 3.0f;
    s.PopupRounding = 4.0f;
    s.GrabRounding = 3.0f;
    s.TabRounding = 3.0f;
    s.ScrollbarRounding = 3.0f;
    s.WindowBorderSize = 1.0f;
    s.FrameBorderSize = 0.0f;
    s.WindowPadding = ImVec2(10, 8);
    s.FramePadding = ImVec2(7, 4);
    s.ItemSpacing = ImVec2(8, 6);
    s.ItemInnerSpacing = ImVec2(6, 4);
    s.IndentSpacing = 14.0f;
    s.ScrollbarSize = 12.0f;
    s.GrabMinSize = 10.0f;
    s.WindowTitleAlign = ImVec2(0.0f, 0.5f);

    ImVec4* c = s.Colors;
    const ImVec4 bg(0.125f, 0.130f, 0.142f, 1.0f);
    const ImVec4 panel(0.150f, 0.155f, 0.170f, 1.0f);
    const ImVec4 frame(0.200f, 0.207f, 0.225f, 1.0f);
    const ImVec4 accent(0.28f, 0.56f, 0.92f, 1.0f);
    c[ImGuiCol_Text] = ImVec4(0.88f, 0.89f, 0.91f, 1.0f);
    c[ImGuiCol_TextDisabled] = ImVec4(0.52f, 0.54f, 0.58f, 1.0f);
    c[ImGuiCol_WindowBg] = panel;
    c[ImGuiCol_ChildBg] = bg;
    c[ImGuiCol_PopupBg] = ImVec4(0.16f, 0.165f, 0.18f, 0.98f);
    c[ImGuiCol_Border] = ImVec4(0.07f, 0.07f, 0.08f, 1.0f);
    c[ImGuiCol_FrameBg] = frame;
    c[ImGuiCol_FrameBgHovered] = ImVec4(0.25f, 0.26f, 0.29f, 1.0f);
    c[ImGuiCol_FrameBgActive] = ImVec4(0.28f, 0.30f, 0.34f, 1.0f);
    c[ImGuiCol_TitleBg] = ImVec4(0.105f, 0.110f, 0.120f, 1.0f);
    c[ImGuiCol_TitleBgActive] = ImVec4(0.115f, 0.120f, 0.132f, 1.0f);
    c[ImGuiCol_TitleBgCollapsed] = c[ImGuiCol_TitleBg];
    c[ImGuiCol_MenuBarBg] = ImVec4(0.105f, 0.110f, 0.120f, 1.0f);
    c[ImGuiCol_ScrollbarBg] = bg;
    c[ImGuiCol_CheckMark] = accent;
    c[ImGuiCol_SliderGrab] = accent;
    c[ImGuiCol_SliderGrabActive] = ImVec4(0.38f, 0.64f, 0.98f, 1.0f);
    c[ImGuiCol_Button] = ImVec4(0.23f, 0.24f, 0.265f, 1.0f);
    c[ImGuiCol_ButtonHovered] = ImVec4(0.29f, 0.31f, 0.35f, 1.0f);
    c[ImGuiCol_ButtonActive] = ImVec4(0.24f, 0.45f, 0.75f, 1.0f);
    c[ImGuiCol_Header] = ImVec4(0.22f, 0.23f, 0.26f, 1.0f);
    c[ImGuiCol_HeaderHovered] = ImVec4(0.27f, 0.29f, 0.33f, 1.0f);
    c[ImGuiCol_HeaderActive] = ImVec4(0.24f, 0.42f, 0.68f, 1.0f);
    c[ImGuiCol_Separator] = ImVec4(0.24f, 0.25f, 0.28f, 1.0f);
    c[ImGuiCol_Tab] = frame;
    c[ImGuiCol_TabActive] = ImVec4(0.24f, 0.42f, 0.68f, 1.0f);
    c[ImGuiCol_TabHovered] = ImVec4(0.30f, 0.50f, 0.78f, 1.0f);
    c[ImGuiCol_TableHeaderBg] = ImVec4(0.18f, 0.185f, 0.20f, 1.0f);
    c[ImGuiCol_TableBorderLight] = ImVec4(0.20f, 0.21f, 0.23f, 1.0f);
    c[ImGuiCol_TableRowBgAlt] = ImVec4(1.0f, 1.0f, 1.0f, 0.025f);
    c[ImGuiCol_ModalWindowDimBg] = ImVec4(0.0f, 0.0f, 0.0f, 0.55f);
}

}  // namespace fs::gui
