#include "core/field_list.h"

#include <cmath>

#include "core/rotation.h"

namespace vfg {
namespace {

// A bound as people write it: 0, 0.01, 1000, 1e5, 1e-6 (the exponent form when it is shorter and
// the exponent is at least 4 in magnitude).
std::string Bound(double v) {
  const std::string plain = fmt::format("{:g}", v);
  std::string sci = fmt::format("{:e}", v);  // d.dddddde[+-]XX
  const std::size_t e = sci.find('e');
  std::string mantissa = sci.substr(0, e);
  mantissa.erase(mantissa.find_last_not_of('0') + 1);
  if (mantissa.back() == '.') mantissa.pop_back();
  const int exponent = std::stoi(sci.substr(e + 1));
  sci = fmt::format("{}e{}", mantissa, exponent);
  const bool large_or_small = exponent >= 4 || exponent <= -4;
  return large_or_small && sci.size() < plain.size() && std::stod(sci) == v ? sci : plain;
}

}  // namespace

bool FieldRule::Admits(double v) const {
  if (std::isnan(v)) return false;
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

std::string FieldRule::Reason() const {
  std::string reason;
  if (std::isinf(hi))
    reason = fmt::format("must be {} {}", lo_open ? ">" : ">=", Bound(lo));
  else if (std::isinf(lo))
    reason = fmt::format("must be {} {}", hi_open ? "<" : "<=", Bound(hi));
  else
    reason = fmt::format("must be in {}{}, {}{}", lo_open ? "(" : "[", Bound(lo), Bound(hi),
                         hi_open ? ")" : "]");
  if (*unit) reason += fmt::format(" {}", unit);
  if (*note) reason += fmt::format(" ({})", note);
  return reason;
}

namespace fields_detail {

void NodeChecker::Require(bool condition, std::string_view key, const std::string& reason) {
  if (condition) return;
  const std::size_t dot = key.find('.'), bracket = key.find('[');
  if (bracket != std::string_view::npos && bracket < dot) {
    // "list[i].rest": the i-th entry of the list
    const std::string_view list = key.substr(0, bracket);
    const std::size_t close = key.find(']', bracket);
    const std::size_t index = std::stoul(std::string(key.substr(bracket + 1, close - bracket - 1)));
    if (node_.Has(list)) {
      const std::vector<ConfigNode> entries = node_.Children(list);
      if (index < entries.size() && close + 1 < key.size())
        NodeChecker(entries[index]).Require(false, key.substr(close + 2), reason);
    }
    node_.Fail(list, reason);
  }
  if (dot != std::string_view::npos)
    if (const std::optional<ConfigNode> child = node_.MaybeChild(key.substr(0, dot)))
      NodeChecker(*child).Require(false, key.substr(dot + 1), reason);
  node_.Fail(key, reason);
}

std::vector<double> ReadPair(const ConfigNode& node, const char* key, bool whole) {
  const std::vector<double> v = node.Get<std::vector<double>>(key);
  const char* what = whole ? "two whole numbers" : "two numbers";
  if (v.size() != 2) node.Fail(key, fmt::format("needs {}, got {}", what, v.size()));
  if (whole && (v[0] != std::floor(v[0]) || v[1] != std::floor(v[1])))
    node.Fail(key, fmt::format("needs {}", what));
  return v;
}

Eigen::Isometry3d ReadPose(const ConfigNode& pose) {
  const Eigen::Vector3d position = pose.Get<Eigen::Vector3d>("position");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (pose.Has("look_at")) {
    pose.Require(!pose.Has("rotation"), "rotation",
                 "give either 'look_at' or 'rotation', not both");
    const Eigen::Vector3d target = pose.Get<Eigen::Vector3d>("look_at");
    const Eigen::Vector3d up = pose.Get<Eigen::Vector3d>("up", Eigen::Vector3d(0, 0, 1));
    pose.Require((target - position).norm() > 1e-9, "look_at", "must differ from 'position'");
    pose.Require(((target - position).normalized().cross(up.normalized())).norm() > 1e-6, "up",
                 "must not be parallel to the viewing direction");
    X = LookAt(position, target, up);
  } else {
    const Eigen::Matrix3d R = pose.Get<Eigen::Matrix3d>("rotation");
    pose.Require(IsRotation(R, 1e-6), "rotation",
                 "must be a rotation matrix (orthonormal, det +1)");
    X.linear() = R;
    X.translation() = position;
  }
  pose.Finish();
  return X;
}

std::string PoseProblem(const Eigen::Isometry3d& X) {
  if (!X.matrix().allFinite()) return "must be finite";
  if (!IsRotation(X.linear(), 1e-6))
    return "rotation must be a rotation matrix (orthonormal, det +1)";
  return "";
}

}  // namespace fields_detail
}  // namespace vfg
