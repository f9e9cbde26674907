#include "marionette/io/pose_prior_file.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "marionette/io/file.hpp"
#include "marionette/io/json_input.hpp"

namespace marionette {
namespace {

using json = nlohmann::ordered_json;
constexpr std::string_view kFormat = "marionette-pose-prior";

json quaternion(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }
json vector(const Eigen::VectorXd& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}
json direction(const std::optional<Eigen::Vector3d>& v) { return v ? json{v->x(), v->y(), v->z()} : json(); }
json rows(const Eigen::MatrixXd& m) {
  json out = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) out.push_back(vector(m.row(i).transpose()));
  return out;
}

struct Reader {
  JsonReader r;

  const nlohmann::json& array(const nlohmann::json& value, const std::string& path, std::size_t min,
                              std::size_t max) const {
    if (!value.is_array() || value.size() < min || value.size() > max)
      r.fail(path, fmt::format("an array of {} to {} entries", min, max), describe_json(value));
    return value;
  }
  double positive(const nlohmann::json& value, const std::string& path) const {
    const double v = r.number(value, path);
    if (!(v > 0.0)) r.fail(path, "a number above 0", describe_json(value));
    return v;
  }
  Eigen::VectorXd numbers(const nlohmann::json& value, const std::string& path, std::size_t size) const {
    array(value, path, size, size);
    Eigen::VectorXd out(static_cast<Eigen::Index>(size));
    for (std::size_t i = 0; i < size; ++i)
      out(static_cast<Eigen::Index>(i)) = r.number(value[i], fmt::format("{}[{}]", path, i));
    return out;
  }
  Eigen::MatrixXd matrix(const nlohmann::json& value, const std::string& path, std::size_t min_rows,
                         std::size_t max_rows, std::size_t columns) const {
    array(value, path, min_rows, max_rows);
    Eigen::MatrixXd out(static_cast<Eigen::Index>(value.size()), static_cast<Eigen::Index>(columns));
    for (std::size_t i = 0; i < value.size(); ++i)
      out.row(static_cast<Eigen::Index>(i)) = numbers(value[i], fmt::format("{}[{}]", path, i), columns).transpose();
    return out;
  }
  // A GPLVM part's numbers (version 1: the whole "gplvm" object) over `features`.
  GplvmPart gplvm_part(const nlohmann::json& g, const std::string& path, std::string name,
                       std::vector<int> features) const {
    GplvmPart m;
    m.name = std::move(name);
    const std::size_t d = features.size();
    m.features = std::move(features);
    m.mean = numbers(r.field(g, path, "mean"), path + ".mean", d);
    m.scales = numbers(r.field(g, path, "scales"), path + ".scales", d);
    for (std::size_t i = 0; i < d; ++i)
      if (!(m.scales(static_cast<Eigen::Index>(i)) > 0.0))
        r.fail(fmt::format("{}.scales[{}]", path, i), "a number above 0", describe_json(g["scales"][i]));
    const std::string k = path + ".kernel";
    const nlohmann::json& kernel = r.field(g, path, "kernel");
    m.kernel.rbf_variance = positive(r.field(kernel, k, "rbf_variance"), k + ".rbf_variance");
    m.kernel.inverse_width = positive(r.field(kernel, k, "inverse_width"), k + ".inverse_width");
    m.kernel.bias = positive(r.field(kernel, k, "bias"), k + ".bias");
    m.kernel.noise_variance = positive(r.field(kernel, k, "noise_variance"), k + ".noise_variance");
    const nlohmann::json& latent = array(r.field(g, path, "latent"), path + ".latent", 2, kMaxPriorActivePoses);
    const nlohmann::json& first = latent[0];
    const std::size_t q = first.is_array() ? first.size() : 0;
    if (q < 1 || q > 6) r.fail(path + ".latent[0]", "an array of 1 to 6 numbers", describe_json(first));
    m.latent = matrix(latent, path + ".latent", 2, kMaxPriorActivePoses, q);
    const auto count = static_cast<std::size_t>(m.latent.rows());
    m.outputs = matrix(r.field(g, path, "outputs"), path + ".outputs", count, count, d);
    return m;
  }
  Eigen::Vector3d direction(const nlohmann::json& value, const std::string& path) const {
    // Kept as written, so that a file reads back to the same text.
    const Eigen::Vector3d v = r.numbers<3>(value, path);
    if (!(std::abs(v.norm() - 1.0) < 1e-6)) r.fail(path, "a unit vector [x, y, z]", describe_json(value));
    return v;
  }
  std::optional<Eigen::Vector3d> optional_direction(const nlohmann::json& value, const std::string& path) const {
    if (value.is_null()) return std::nullopt;
    return direction(value, path);
  }
  // Columns left, up, forward: orthonormal and right-handed (forward = left x up).
  Eigen::Matrix3d body_frame(const nlohmann::json& value, const std::string& path) const {
    if (!value.is_object()) r.fail(path, "an object", describe_json(value));
    Eigen::Matrix3d frame;
    frame << direction(r.field(value, path, "left"), path + ".left"),
        direction(r.field(value, path, "up"), path + ".up"),
        direction(r.field(value, path, "forward"), path + ".forward");
    if (!(frame.transpose() * frame).isIdentity(1e-6) || !(frame.determinant() > 0.0))
      r.fail(path, "orthonormal left, up and forward (forward = left x up)", "axes that are not");
    return frame;
  }
  Eigen::Quaterniond rotation(const nlohmann::json& value, const std::string& path) const {
    const Eigen::Vector4d q = r.numbers<4>(value, path);
    if (!(q.norm() > 0.5 && q.norm() < 2.0)) r.fail(path, "a unit quaternion [w, x, y, z]", describe_json(value));
    // One already unit as written is kept, so that a file reads back to the same text.
    const Eigen::Quaterniond read(q(0), q(1), q(2), q(3));
    return std::abs(q.norm() - 1.0) < 1e-12 ? read : read.normalized();
  }
};

}  // namespace

std::string format_pose_prior(const PosePrior& prior) {
  json layout = {{"hips", prior.layout.hips},
                 {"hips_reference_world", quaternion(prior.layout.hips_reference_world)},
                 {"hips_reference_height", prior.layout.hips_reference_height},
                 {"leg_length", prior.layout.leg_length},
                 {"alignment", json()},
                 {"joints", json::array()}};
  if (const auto& a = prior.layout.alignment) {
    const Eigen::Matrix3d& frame = a->body_frame;
    layout["alignment"] = {
        {"body_frame",
         {{"left", direction(frame.col(0))}, {"up", direction(frame.col(1))}, {"forward", direction(frame.col(2))}}},
        {"hips_world", quaternion(a->hips_world)},
        {"hips_height", a->hips_height},
        {"lowest_leg_height", a->lowest_leg_height}};
  }
  for (const PoseFeatureJoint& j : prior.layout.joints)
    layout["joints"].push_back({{"name", escape_bytes(j.name)},
                                {"role", j.role ? json(std::string(humanoid_role_name(*j.role))) : json()},
                                {"role_index", j.role_index},
                                {"part", std::string(body_part_name(j.part))},
                                {"reference_local", quaternion(j.reference_local)},
                                {"reference_parent_world", quaternion(j.reference_parent_world)},
                                {"mean_local", quaternion(j.mean_local)},
                                {"mean_parent_world", quaternion(j.mean_parent_world)},
                                {"mean_bone", direction(j.mean_bone)}});
  json out = {{"format", kFormat},
              {"version", kPosePriorFileVersion},
              {"model", prior.kind()},
              {"style", escape_bytes(prior.style)},
              {"skeleton", escape_bytes(prior.skeleton)},
              {"training_frames", prior.training_frames},
              {"layout", layout}};
  if (const auto* m = std::get_if<GaussianPoseModel>(&prior.model)) {
    out["pca"] = {{"mean", vector(m->mean)},
                  {"components", rows(m->components.transpose())},
                  {"variances", vector(m->variances)},
                  {"residual_variance", m->residual_variance}};
  } else {
    json parts = json::array();
    for (const GplvmPart& g : std::get<GplvmPoseModel>(prior.model).parts)
      parts.push_back({{"name", g.name},
                       {"features", g.features},
                       {"mean", vector(g.mean)},
                       {"scales", vector(g.scales)},
                       {"kernel",
                        {{"rbf_variance", g.kernel.rbf_variance},
                         {"inverse_width", g.kernel.inverse_width},
                         {"bias", g.kernel.bias},
                         {"noise_variance", g.kernel.noise_variance}}},
                       {"latent", rows(g.latent)},
                       {"outputs", rows(g.outputs)}});
    out["gplvm"] = {{"parts", parts}};
  }
  return out.dump(1) + "\n";
}

PosePrior parse_pose_prior(std::string_view text, std::string_view file) {
  const Reader in{JsonReader(std::string(file))};
  const JsonReader& r = in.r;
  const nlohmann::json root = parse_json_text(text, r.file());
  if (!root.is_object()) r.fail("$", "a pose prior object", describe_json(root));
  const nlohmann::json& format = r.field(root, "", "format");
  if (!format.is_string() || format.get<std::string>() != kFormat)
    r.fail("format", fmt::format("\"{}\"", kFormat), describe_json(format));
  const nlohmann::json& version_field = r.field(root, "", "version");
  if (!version_field.is_number_integer() || version_field.get<long long>() < 1 ||
      version_field.get<long long>() > kPosePriorFileVersion)
    r.fail("version", fmt::format("1 to {}", kPosePriorFileVersion), describe_json(version_field));
  const auto version = static_cast<int>(version_field.get<long long>());

  PosePrior prior;
  const auto text_field = [&](const char* name) {
    const auto value = unescape_bytes(r.string(r.field(root, "", name), name));
    if (!value) r.fail(name, "a name", describe_json(root[name]));
    return *value;
  };
  prior.style = text_field("style");
  prior.skeleton = text_field("skeleton");
  const nlohmann::json& frames = r.field(root, "", "training_frames");
  if (!frames.is_number_integer() || frames.get<long long>() < 0 || frames.get<long long>() > (1LL << 31) - 1)
    r.fail("training_frames", "a count", describe_json(frames));
  prior.training_frames = static_cast<int>(frames.get<long long>());

  const nlohmann::json& layout = r.field(root, "", "layout");
  if (!layout.is_object()) r.fail("layout", "an object", describe_json(layout));
  const auto hips = unescape_bytes(r.string(r.field(layout, "layout", "hips"), "layout.hips"));
  if (!hips) r.fail("layout.hips", "a joint name", describe_json(layout["hips"]));
  prior.layout.hips = *hips;
  prior.layout.hips_reference_world =
      in.rotation(r.field(layout, "layout", "hips_reference_world"), "layout.hips_reference_world");
  prior.layout.hips_reference_height =
      r.number(r.field(layout, "layout", "hips_reference_height"), "layout.hips_reference_height");
  prior.layout.leg_length = in.positive(r.field(layout, "layout", "leg_length"), "layout.leg_length");
  if (version >= 3) {
    const nlohmann::json& a = r.field(layout, "layout", "alignment");
    if (!a.is_null()) {
      if (!a.is_object()) r.fail("layout.alignment", "an object or null", describe_json(a));
      PoseFeatureAlignment alignment;
      alignment.body_frame = in.body_frame(r.field(a, "layout.alignment", "body_frame"), "layout.alignment.body_frame");
      alignment.hips_world = in.rotation(r.field(a, "layout.alignment", "hips_world"), "layout.alignment.hips_world");
      alignment.hips_height = r.number(r.field(a, "layout.alignment", "hips_height"), "layout.alignment.hips_height");
      alignment.lowest_leg_height =
          r.number(r.field(a, "layout.alignment", "lowest_leg_height"), "layout.alignment.lowest_leg_height");
      prior.layout.alignment = alignment;
    }
  }
  const nlohmann::json& joints = in.array(r.field(layout, "layout", "joints"), "layout.joints", 0, kMaxPriorJoints);
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const std::string path = fmt::format("layout.joints[{}]", i);
    const nlohmann::json& j = joints[i];
    if (!j.is_object()) r.fail(path, "an object", describe_json(j));
    PoseFeatureJoint joint;
    const auto name = unescape_bytes(r.string(r.field(j, path, "name"), path + ".name"));
    if (!name) r.fail(path + ".name", "a joint name", describe_json(j["name"]));
    joint.name = *name;
    const nlohmann::json& role = r.field(j, path, "role");
    if (!role.is_null()) {
      joint.role = parse_humanoid_role(r.string(role, path + ".role"));
      if (!joint.role)
        r.fail(path + ".role", "a humanoid role (\"spine\", \"left_hand\", ...) or null", describe_json(role));
    }
    const nlohmann::json& index = r.field(j, path, "role_index");
    if (!index.is_number_integer() || index.get<long long>() < 0 || index.get<long long>() >= kMaxPriorJoints)
      r.fail(path + ".role_index", fmt::format("an index from 0 to {}", kMaxPriorJoints - 1), describe_json(index));
    joint.role_index = static_cast<int>(index.get<long long>());
    if (version >= 2) {
      const auto part = parse_body_part(r.string(r.field(j, path, "part"), path + ".part"));
      if (!part)
        r.fail(path + ".part", "a body part (\"legs\", \"torso\", \"left_arm\" or \"right_arm\")",
               describe_json(j["part"]));
      joint.part = *part;
    } else if (joint.role) {
      joint.part = body_part_of_role(*joint.role);
    }
    joint.reference_local = in.rotation(r.field(j, path, "reference_local"), path + ".reference_local");
    joint.reference_parent_world =
        in.rotation(r.field(j, path, "reference_parent_world"), path + ".reference_parent_world");
    joint.mean_local = joint.reference_local;
    joint.mean_parent_world = joint.reference_parent_world;
    if (version >= 3) {
      joint.mean_local = in.rotation(r.field(j, path, "mean_local"), path + ".mean_local");
      joint.mean_parent_world = in.rotation(r.field(j, path, "mean_parent_world"), path + ".mean_parent_world");
      joint.mean_bone = in.optional_direction(r.field(j, path, "mean_bone"), path + ".mean_bone");
    }
    prior.layout.joints.push_back(joint);
  }
  const auto d = static_cast<std::size_t>(prior.layout.dimensions());

  const nlohmann::json& model = r.field(root, "", "model");
  const std::string kind = r.string(model, "model");
  if (kind == "pca") {
    const nlohmann::json& p = r.field(root, "", "pca");
    GaussianPoseModel m;
    m.mean = in.numbers(r.field(p, "pca", "mean"), "pca.mean", d);
    m.components = in.matrix(r.field(p, "pca", "components"), "pca.components", 1, d, d).transpose();
    const auto k = static_cast<std::size_t>(m.components.cols());
    m.variances = in.numbers(r.field(p, "pca", "variances"), "pca.variances", k);
    for (std::size_t i = 0; i < k; ++i)
      if (!(m.variances(static_cast<Eigen::Index>(i)) > 0.0))
        r.fail(fmt::format("pca.variances[{}]", i), "a number above 0", describe_json(p["variances"][i]));
    m.residual_variance = in.positive(r.field(p, "pca", "residual_variance"), "pca.residual_variance");
    // The components must be orthonormal for the covariance to be what the file says.
    const Eigen::MatrixXd gram = m.components.transpose() * m.components;
    if (!gram.isIdentity(1e-6)) r.fail("pca.components", "orthonormal directions", "directions that are not");
    prior.model = std::move(m);
  } else if (kind == "gplvm") {
    const nlohmann::json& g = r.field(root, "", "gplvm");
    if (!g.is_object()) r.fail("gplvm", "an object", describe_json(g));
    GplvmPoseModel m;
    if (version == 1) {
      std::vector<int> every(d);
      std::iota(every.begin(), every.end(), 0);
      m.parts.push_back(in.gplvm_part(g, "gplvm", "body", std::move(every)));
    } else {
      const nlohmann::json& parts = in.array(r.field(g, "gplvm", "parts"), "gplvm.parts", 1, kMaxPriorParts);
      // The parts' features partition the layout's: each once, ascending within a part.
      std::vector<bool> seen(d, false);
      for (std::size_t i = 0; i < parts.size(); ++i) {
        const std::string path = fmt::format("gplvm.parts[{}]", i);
        const nlohmann::json& part = parts[i];
        if (!part.is_object()) r.fail(path, "an object", describe_json(part));
        const auto name = unescape_bytes(r.string(r.field(part, path, "name"), path + ".name"));
        if (!name) r.fail(path + ".name", "a name", describe_json(part["name"]));
        const nlohmann::json& features = in.array(r.field(part, path, "features"), path + ".features", 1, d);
        std::vector<int> columns;
        for (std::size_t c = 0; c < features.size(); ++c) {
          const nlohmann::json& f = features[c];
          const std::string at = fmt::format("{}.features[{}]", path, c);
          if (!f.is_number_integer() || f.get<long long>() < 0 || f.get<long long>() >= static_cast<long long>(d))
            r.fail(at, fmt::format("a feature index from 0 to {}", d - 1), describe_json(f));
          const auto column = static_cast<int>(f.get<long long>());
          if ((!columns.empty() && column <= columns.back()) || seen[static_cast<std::size_t>(column)])
            r.fail(at, "a feature no part has yet, above the part's last", describe_json(f));
          seen[static_cast<std::size_t>(column)] = true;
          columns.push_back(column);
        }
        m.parts.push_back(in.gplvm_part(part, path, *name, std::move(columns)));
      }
      const auto missing = std::find(seen.begin(), seen.end(), false);
      if (missing != seen.end())
        r.fail("gplvm.parts", "parts that hold every feature",
               fmt::format("none with feature {}", missing - seen.begin()));
    }
    prior.model = std::move(m);
  } else {
    r.fail("model", "\"pca\" or \"gplvm\"", describe_json(model));
  }
  return prior;
}

PosePrior read_pose_prior(const std::filesystem::path& path) {
  return parse_pose_prior(read_file(path, std::size_t{1} << 28), path.string());
}

void write_pose_prior(const std::filesystem::path& path, const PosePrior& prior) {
  write_file_atomically(path, format_pose_prior(prior));
}

}  // namespace marionette
