#include "ui/gfx/texture_registry.h"

#include <unordered_map>

namespace egonav::ui {
namespace {

struct Note {
  uint64_t version = 0;
  bool opaque = false;
};
struct Registry {
  uint64_t last_version = 0;
  std::unordered_map<uintptr_t, Note> by_texture;
};
Registry& TheRegistry() {
  static Registry r;
  return r;
}
Note Find(uintptr_t texture_id) {
  const Registry& r = TheRegistry();
  const auto it = r.by_texture.find(texture_id);
  return it == r.by_texture.end() ? Note{} : it->second;
}

}  // namespace

void NoteTextureContentChanged(uintptr_t texture_id, bool opaque) {
  Registry& r = TheRegistry();
  r.by_texture[texture_id] = {++r.last_version, opaque};
}

void ForgetTexture(uintptr_t texture_id) { TheRegistry().by_texture.erase(texture_id); }

uint64_t TextureContentVersion(uintptr_t texture_id) { return Find(texture_id).version; }
bool TextureIsOpaque(uintptr_t texture_id) { return Find(texture_id).opaque; }

}  // namespace egonav::ui
