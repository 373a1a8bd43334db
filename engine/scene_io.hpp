#pragma once
// Scene files.
//
// jamfarm JSON scene (docs/scene-format.md): one object
//   { "format": "jamfarm-scene", "version": 1,
//     "box":   {"lx", "ly", "lz"[, "periodic_z"]},
//     "model": {"kn", "kt", "gamma_n", "gamma_t", "mu", "dt"[, "top_plate_mass": "plate"|"grain"]},
//     "time", "step",
//     "grains":       {"x": [[x,y,z],...], "v", "omega", "diameter": [...], "mass": [...]},
//     "bottom_plate": {"x", "diameter", "mass"},
//     "top_plate":    {"x", "diameter", "mass", "displacement": [dx,dy], "velocity": [vx,vy]},
//     "contacts":     [[i, j, ux, uy, uz], ...] }
// Doubles are written in their shortest exact form: a scene read back is the
// same scene, bit for bit.
//
// LAMMPS data files (write_data, atom_style sphere): "Atoms # sphere" rows
// id type diameter density x y z, an optional Velocities section; types map to
// grains / bottom plate / top plate (1, 2, 3 by default); z is shifted so that
// the bottom plate's inner face is at z = 0 and lz is the gap between the
// plates' inner faces.
#include <iosfwd>
#include <string>

#include "engine/scene.hpp"

namespace jamfarm {

void write_scene_json(const Scene& s, std::ostream& out);
void write_scene_json(const Scene& s, const std::string& path);
Scene read_scene_json(std::istream& in, const std::string& name = "<stream>");
Scene read_scene_json(const std::string& path);

struct LammpsTypes {
  int grain = 1, bottom = 2, top = 3;
};
Scene read_lammps_data(std::istream& in, const ModelParams& model, const std::string& name = "<stream>",
                       const LammpsTypes& types = {});
Scene read_lammps_data(const std::string& path, const ModelParams& model, const LammpsTypes& types = {});

// Reads either format, telling them apart by content (a JSON object starts with '{').
Scene read_scene_file(const std::string& path, const ModelParams& model_for_lammps);

}  // namespace jamfarm
