// The edits a RenderSession consumes (design.md, "Data flow"): the scene
// edits of scene/scene_edit.h, which the session's world applies by the same
// applyEdit as the studio's document, and the session's own commands and
// requests (render options, load, play, selection, overlay; pick and
// snapshot, answered in queue order). Every edit aimed at an object carries
// the object's stable id; the poster assigns the id of an added object (the
// document is the editor-side truth), and an id deleted and added again
// (undo) is the same object back.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>
#include <type_traits>
#include <variant>

#include "render/progressive_renderer.h"
#include "scene/scene.h"
#include "scene/scene_edit.h"

namespace hgrid::edit {

struct SetRenderOptions {  // size, spp, mode, seed, trace depth, previews
  RenderOptions options;
};
struct LoadScene {  // replaces everything but the render options
  std::shared_ptr<const Scene> scene;
};
struct SetPlaying {  // the motion paths play (moves through the queue) or pause
  bool playing = false;
};
struct Select {  // the object whose cells the grid overlay marks
  std::optional<SceneObjectId> id;
};
struct SetOverlay {  // publish a grid overlay with each changed structure
  bool enabled = false;
  std::size_t cellCapPerLevel = 4096;
};
// Requests, answered by the worker in queue order (a pick with nothing
// queued before it is answered between two tiles of a pass).
struct Pick {  // the object seen through pixel (x, y) of the render size
  int x = 0, y = 0;
  std::function<void(std::optional<SceneObjectId>)> done;
  // The view the pixel is of, when not the session's own: the camera and
  // size of the frame the user clicked on (a newer one may be rendering).
  std::optional<Camera> camera;
  int width = 0, height = 0;  // 0: the render size
};
struct Snapshot {  // a copy of the worker's scene
  std::function<void(Scene)> done;
};

}  // namespace hgrid::edit

namespace hgrid {

namespace detail {
template <class Variant, class... More>
struct VariantWith;
template <class... Alternatives, class... More>
struct VariantWith<std::variant<Alternatives...>, More...> {
  using type = std::variant<Alternatives..., More...>;
};
template <class T, class Variant>
struct IsAlternative;
template <class T, class... Alternatives>
struct IsAlternative<T, std::variant<Alternatives...>> : std::disjunction<std::is_same<T, Alternatives>...> {};
}  // namespace detail

// One flat variant: the scene edits, then the session's commands.
using Edit = detail::VariantWith<SceneEdit, edit::SetRenderOptions, edit::LoadScene, edit::SetPlaying, edit::Select,
                                 edit::SetOverlay, edit::Pick, edit::Snapshot>::type;

// Whether an alternative of Edit is a scene edit (for visitors over an Edit).
template <class T>
inline constexpr bool kIsSceneEdit = detail::IsAlternative<std::remove_cvref_t<T>, SceneEdit>::value;

// The scene edit an Edit holds, if it holds one; and a scene edit as an
// Edit (what the document posts after applying it to its own scene).
std::optional<SceneEdit> sceneEditOf(const Edit& edit);
Edit toEdit(SceneEdit edit);

std::string_view editName(const Edit& edit);  // "add", "move", "load scene", ...
// The object an edit aims at, if one (the scene edits' editTarget).
std::optional<SceneObjectId> editTarget(const Edit& edit);

}  // namespace hgrid
