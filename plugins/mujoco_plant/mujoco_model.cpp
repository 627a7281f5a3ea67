#include "mujoco_model.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "mjcf_writer.hpp"

namespace emma::mujoco_plant {

ModelPtr compile_model(const std::string& mjcf, const World* world) {
  // mjVFS holds its file table inline (some 2 MB): on the heap, not the stack.
  const auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "emma_plant.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(mjcf.size())) != 0)
    throw std::runtime_error("mujoco_plant: MuJoCo's virtual file system refused the model text");
  const int file = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[file], mjcf.data(), mjcf.size());
  char error[1000] = "";
  ModelPtr model(mj_loadXML(name, vfs.get(), error, sizeof(error)));
  mj_deleteVFS(vfs.get());
  if (!model)
    throw std::runtime_error(std::string("mujoco_plant: MuJoCo rejected the generated MJCF: ") + error);
  if (world != nullptr && !world->terrain.empty()) {
    const int field = require_id(*model, mjOBJ_HFIELD, kTerrainField);
    const HeightFieldData data = height_field(world->terrain);
    const int count = model->hfield_nrow[field] * model->hfield_ncol[field];
    if (count != static_cast<int>(data.samples.size()))
      throw std::runtime_error("mujoco_plant: the height field's size does not match the terrain's");
    std::copy(data.samples.begin(), data.samples.end(), model->hfield_data + model->hfield_adr[field]);
  }
  return model;
}

int require_id(const mjModel& m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(&m, type, name.c_str());
  if (id < 0) throw std::runtime_error("mujoco_plant: the generated model has no '" + name + "'");
  return id;
}

}  // namespace emma::mujoco_plant
