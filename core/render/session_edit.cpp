#include "render/session_edit.h"

#include <utility>

namespace hgrid {

std::optional<SceneEdit> sceneEditOf(const Edit& edit) {
  return std::visit(
      [](const auto& e) -> std::optional<SceneEdit> {
        if constexpr (kIsSceneEdit<decltype(e)>)
          return SceneEdit(e);
        else
          return std::nullopt;
      },
      edit);
}

Edit toEdit(SceneEdit edit) {
  return std::visit([](auto&& e) -> Edit { return std::move(e); }, std::move(edit));
}

std::string_view editName(const Edit& edit) {
  return std::visit(Overloaded{
                        [](const edit::SetRenderOptions&) -> std::string_view { return "set render options"; },
                        [](const edit::LoadScene&) -> std::string_view { return "load scene"; },
                        [](const edit::SetPlaying&) -> std::string_view { return "set playing"; },
                        [](const edit::Select&) -> std::string_view { return "select"; },
                        [](const edit::SetOverlay&) -> std::string_view { return "set overlay"; },
                        [](const edit::Pick&) -> std::string_view { return "pick"; },
                        [](const edit::Snapshot&) -> std::string_view { return "snapshot"; },
                        [](const auto& e) { return editName(SceneEdit(e)); },  // the scene edits name themselves
                    },
                    edit);
}

std::optional<SceneObjectId> editTarget(const Edit& edit) {
  const auto scene = sceneEditOf(edit);
  return scene ? editTarget(*scene) : std::nullopt;
}

}  // namespace hgrid
