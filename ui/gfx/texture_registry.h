// What the renderer knows about the textures ImGui draws, from whoever writes
// into them:
// - a content version: a draw command showing a texture looks the same to
//   ImGui when only the texture's pixels changed (the next video frame
//   uploaded into the same texture), so the damage tracker (draw_damage.h)
//   compares versions along with geometry;
// - whether every texel is opaque: an opaque picture hides what was drawn
//   under it, which the incremental renderer then skips.
// UI thread only, like every GL call.
#pragma once

#include <cstdint>

namespace egonav::ui {

// Gives the texture a version no texture has had before: also call it after
// creating a texture, so a reused GL name never looks unchanged.
void NoteTextureContentChanged(uintptr_t texture_id, bool opaque);
// Call before deleting the texture: GL reuses names (and a new context starts
// them again), and a later texture must not inherit this one's notes.
void ForgetTexture(uintptr_t texture_id);
// 0 for a texture never noted.
uint64_t TextureContentVersion(uintptr_t texture_id);
// True only when the last note said so.
bool TextureIsOpaque(uintptr_t texture_id);

}  // namespace egonav::ui
