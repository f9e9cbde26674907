#pragma once
// COLLADA files that crashed assimp (issue 16), built at test time from one small skinned triangle: each
// variant changes one thing of it.
#include <string>
#include <vector>

#include <fmt/format.h>

namespace marionette::testing {

struct ColladaParts {
  std::string position_count = "9";   // the positions' float_array count
  std::string position_stride = "3";  // their accessor's stride
  std::string weight_indices = "0 0 0 0 0 0";
  std::string scene_nodes = R"(<node id="bone" sid="bone" name="bone" type="JOINT"/>)";
  std::string library_nodes;
};

inline std::string collada(const ColladaParts& p) {
  return fmt::format(R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
 <asset><unit meter="1"/><up_axis>Y_UP</up_axis></asset>
 <library_geometries><geometry id="mesh" name="mesh"><mesh>
  <source id="pos"><float_array id="pos-array" count="{}">0 0 0 1 0 0 0 1 0</float_array>
   <technique_common><accessor source="#pos-array" count="3" stride="{}">
    <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor>
   </technique_common></source>
  <vertices id="verts"><input semantic="POSITION" source="#pos"/></vertices>
  <triangles count="1"><input semantic="VERTEX" source="#verts" offset="0"/><p>0 1 2</p></triangles>
 </mesh></geometry></library_geometries>
 <library_controllers><controller id="skin"><skin source="#mesh">
  <bind_shape_matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</bind_shape_matrix>
  <source id="joints"><Name_array id="joints-array" count="1">bone</Name_array>
   <technique_common><accessor source="#joints-array" count="1" stride="1"><param name="JOINT" type="name"/></accessor>
   </technique_common></source>
  <source id="binds"><float_array id="binds-array" count="16">1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</float_array>
   <technique_common><accessor source="#binds-array" count="1" stride="16"><param name="TRANSFORM" type="float4x4"/>
   </accessor></technique_common></source>
  <source id="weights"><float_array id="weights-array" count="1">1</float_array>
   <technique_common><accessor source="#weights-array" count="1" stride="1"><param name="WEIGHT" type="float"/></accessor>
   </technique_common></source>
  <joints><input semantic="JOINT" source="#joints"/><input semantic="INV_BIND_MATRIX" source="#binds"/></joints>
  <vertex_weights count="3"><input semantic="JOINT" source="#joints" offset="0"/>
   <input semantic="WEIGHT" source="#weights" offset="1"/><vcount>1 1 1</vcount><v>{}</v></vertex_weights>
 </skin></controller></library_controllers>
 <library_nodes>{}</library_nodes>
 <library_visual_scenes><visual_scene id="scene">
  {}
  <node id="body" name="body"><instance_controller url="#skin"><skeleton>#bone</skeleton></instance_controller></node>
 </visual_scene></library_visual_scenes>
 <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)",
                     p.position_count, p.position_stride, p.weight_indices, p.library_nodes, p.scene_nodes);
}

struct HostileCollada {
  std::string name;  // what it does, as a file name
  std::string text;
};

inline std::vector<HostileCollada> hostile_collada_files() {
  std::vector<HostileCollada> files;
  ColladaParts p;
  p.position_count = "-9";
  files.push_back({"negative_float_array_count.dae", collada(p)});
  p = {};
  p.position_stride = "4294967295";
  files.push_back({"huge_accessor_stride.dae", collada(p)});
  p = {};
  p.weight_indices = "2147483647 0 0 0 0 0";
  files.push_back({"weight_joint_index_2147483647.dae", collada(p)});
  p = {};
  p.library_nodes = R"(<node id="loop" name="loop"><instance_node url="#loop"/></node>)";
  p.scene_nodes += R"(<node id="top" name="top"><instance_node url="#loop"/></node>)";
  files.push_back({"node_instancing_itself.dae", collada(p)});
  p = {};
  std::string nested;
  constexpr int kDepth = 20000;
  for (int d = 0; d < kDepth; ++d) nested += fmt::format(R"(<node id="n{}" name="n{}">)", d, d);
  for (int d = 0; d < kDepth; ++d) nested += "</node>";
  p.scene_nodes += nested;
  files.push_back({"nodes_nested_20000_deep.dae", collada(p)});
  return files;
}

}  // namespace marionette::testing
