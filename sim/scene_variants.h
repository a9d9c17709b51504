#pragma once
// Scene variants of a world (scene.h): the mapped scene is the world as its file describes it;
// a variant is that scene with changes applied, either declared in the file (`scenes:`) or, for
// `changed` when the file declares none, derived from the world by fixed rules
// (deriveChangedScene). `tether-sim --scene NAME` selects one.

#include <string>
#include <vector>

#include "sim/camera_renderer.h"
#include "sim/scene.h"
#include "sim/world.h"

namespace tether::common {
class ParamReader;
}

namespace tether::sim {

// The people of the world's current scene at time t (s), as bodies for the renderer.
std::vector<RobotBody> peopleAt(const World& world, double t);

// The changed scene for a world that declares none: the light 20 % dimmer and from 90 deg
// further round; the ceiling lamp nearest the middle of the first room off; in each room two
// people walking across it, one along and one across; the first box that can move 30 cm along
// one of its sides without hitting anything moved so; the first poster replaced by a picture no
// poster of the world shows. Textures come from the world's texture directory.
SceneVariant deriveChangedScene(const World& world);

// Applies scene `name` to the world ("mapped": unchanged; a declared variant; "changed": the
// declared one or else deriveChangedScene). Throws common::ParamError naming the world, the
// scene and the problem (unknown name, a box moved onto a robot's start or station, an index
// out of range).
void applyScene(World& world, const std::string& name);
// The scene names a world offers: "mapped", its declared variants and "changed".
std::vector<std::string> sceneNames(const World& world);

// The `scenes:` mapping of a world file (loads the textures it names into `textures`).
std::vector<SceneVariant> readScenes(common::ParamReader& r, const World& world,
                                     TextureLibrary& textures);

}  // namespace tether::sim
