// Reading and writing Acclaim .asf skeletons and .amc motions (see asf_amc.h).
#include "io/asf_amc.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "io/atomic_file.h"
#include "io/number_format.h"
#include "io/text_reader.h"

namespace motionlab {
namespace {

constexpr size_t kMaxBones = 10000;

std::string lower(std::string_view text) {
  std::string result(text);
  for (char& c : result) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return result;
}

bool parseDof(std::string_view token, Dof& dof) {
  static const std::map<std::string, Dof> names = {{"tx", Dof::Tx}, {"ty", Dof::Ty},
                                                   {"tz", Dof::Tz}, {"rx", Dof::Rx},
                                                   {"ry", Dof::Ry}, {"rz", Dof::Rz}};
  const auto found = names.find(lower(token));
  if (found == names.end()) return false;
  dof = found->second;
  return true;
}

// The rotation axes of a dof list in the order listed, which (the specification, CMU's and
// Vicon's notes) is the order they apply: "dof rz rx ry" turns about z first.
std::vector<int> rotationSequence(const std::vector<Dof>& dofs) {
  std::vector<int> axes;
  for (Dof dof : dofs)
    if (isRotation(dof)) axes.push_back(dofAxis(dof));
  return axes;
}

// Whether composing in `order` applies the listed axes in the listed order (axes that are
// not listed have no dof, so where they fall does not matter).
bool agrees(const std::vector<int>& sequence, const RotationOrder& order) {
  size_t next = 0;
  for (int axis : order)
    if (next < sequence.size() && sequence[next] == axis) ++next;
  return next == sequence.size();
}

// The listed axes first, the others after them.
RotationOrder orderOf(const std::vector<int>& sequence) {
  std::vector<int> axes = sequence;
  for (int axis = 0; axis < 3; ++axis)
    if (std::find(axes.begin(), axes.end(), axis) == axes.end()) axes.push_back(axis);
  return {axes[0], axes[1], axes[2]};
}

std::string sequenceText(const std::vector<int>& sequence) {
  std::string text;
  for (int axis : sequence) text += std::string(text.empty() ? "" : " ") + "r" + "xyz"[axis];
  return text;
}

// The sections of an ASF file; keywords inside a section are only valid there.
enum class Section { None, Units, Documentation, Root, BoneData, Hierarchy, Ignored };

class AsfParser {
 public:
  explicit AsfParser(const std::string& path) : reader_(path) {}

  AsfSkeleton parse() {
    const auto& lines = reader_.lines();
    Section section = Section::None;
    bool sawBoneData = false, sawRoot = false;
    for (lineIndex_ = 0; lineIndex_ < lines.size(); ++lineIndex_) {
      const std::string& raw = lines[lineIndex_];
      const auto tokens = TextReader::tokens(raw);
      if (tokens.empty() || tokens[0].front() == '#') continue;
      if (tokens[0].front() == ':') {
        if (inBone_)
          fail("section '" + std::string(tokens[0]) +
               "' starts inside an unfinished bone (missing 'end')");
        const std::string keyword = lower(tokens[0]);
        if (keyword == ":version") {
          skeleton_.version = tokens.size() > 1 ? std::string(tokens[1]) : "";
          section = Section::None;
        } else if (keyword == ":name") {
          skeleton_.name = tokens.size() > 1 ? std::string(tokens[1]) : "";
          section = Section::None;
        } else if (keyword == ":units") {
          section = Section::Units;
        } else if (keyword == ":documentation") {
          section = Section::Documentation;
        } else if (keyword == ":root") {
          section = Section::Root;
          sawRoot = true;
        } else if (keyword == ":bonedata") {
          section = Section::BoneData;
          sawBoneData = true;
        } else if (keyword == ":hierarchy") {
          section = Section::Hierarchy;
          hierarchyLine_ = line();
        } else {
          // Other sections (e.g. :skin) carry nothing MotionLab uses.
          section = Section::Ignored;
        }
        continue;
      }
      switch (section) {
        case Section::Units:
          parseUnits(tokens);
          break;
        case Section::Documentation:
          appendDocumentation(raw);
          break;
        case Section::Root:
          parseRoot(tokens);
          break;
        case Section::BoneData:
          parseBoneLine(tokens);
          break;
        case Section::Hierarchy:
          parseHierarchyLine(tokens);
          break;
        case Section::Ignored:
          break;
        case Section::None:
          fail("unexpected '" + std::string(tokens[0]) + "' outside any section");
      }
    }
    if (inBone_)
      failAt(static_cast<int>(lines.size()),
             "file ends inside bone '" + bone_.name + "' (missing 'end'; truncated?)");
    if (!sawRoot) failAt(0, "no :root section");
    if (!sawBoneData) failAt(0, "no :bonedata section");
    if (hierarchyLine_ == 0) failAt(0, "no :hierarchy section");
    if (inHierarchyBlock_)
      failAt(static_cast<int>(lines.size()), ":hierarchy has no closing 'end' (truncated?)");
    finishHierarchy();
    // The root's rotation sequence is its `order` line (Softimage writes RZ RY RX with axis
    // XYZ); `axis` orders only the orientation, and MotionLab uses one order for both.
    const std::vector<int> rootSequence = rotationSequence(skeleton_.rootOrder);
    if (!agrees(rootSequence, skeleton_.rootAxisOrder))
      skeleton_.rootAxisOrder = orderOf(rootSequence);
    return std::move(skeleton_);
  }

 private:
  int line() const { return static_cast<int>(lineIndex_) + 1; }
  [[noreturn]] void fail(const std::string& message) const { reader_.fail(line(), message); }
  [[noreturn]] void failAt(int lineNumber, const std::string& message) const {
    reader_.fail(lineNumber, message);
  }
  double number(std::string_view token, const std::string& what) const {
    return reader_.toDouble(token, line(), what);
  }

  void expectCount(const std::vector<std::string_view>& tokens, size_t count,
                   const std::string& what) const {
    if (tokens.size() != count)
      fail("'" + std::string(tokens[0]) + "' needs " + std::to_string(count - 1) + " " + what +
           ", found " + std::to_string(tokens.size() - 1));
  }

  Eigen::Vector3d vector3(const std::vector<std::string_view>& tokens, size_t first,
                          const std::string& what) const {
    return Eigen::Vector3d(number(tokens[first], what), number(tokens[first + 1], what),
                           number(tokens[first + 2], what));
  }

  RotationOrder order(std::string_view token) const {
    try {
      return parseRotationOrder(std::string(token));
    } catch (const std::invalid_argument& error) {
      fail(error.what());
    }
  }

  void parseUnits(const std::vector<std::string_view>& tokens) {
    const std::string key = lower(tokens[0]);
    expectCount(tokens, 2, "value");
    if (key == "mass") {
      skeleton_.massUnit = number(tokens[1], "mass unit");
    } else if (key == "length") {
      skeleton_.lengthUnit = number(tokens[1], "length unit");
      if (skeleton_.lengthUnit <= 0) fail("length unit must be positive");
    } else if (key == "angle") {
      const std::string unit = lower(tokens[1]);
      if (unit == "deg" || unit == "degree" || unit == "degrees") {
        skeleton_.anglesInDegrees = true;
      } else if (unit == "rad" || unit == "radian" || unit == "radians") {
        skeleton_.anglesInDegrees = false;
      } else {
        fail("angle unit '" + std::string(tokens[1]) + "' is neither deg nor rad");
      }
    } else {
      fail("unknown unit '" + std::string(tokens[0]) + "' (expected mass, length or angle)");
    }
  }

  void appendDocumentation(const std::string& raw) {
    const size_t start = raw.find_first_not_of(" \t");
    if (!skeleton_.documentation.empty()) skeleton_.documentation += '\n';
    skeleton_.documentation += raw.substr(start == std::string::npos ? raw.size() : start);
  }

  // Radians to degrees multiplies by 57.3: a huge but finite value in radians overflows.
  double angleToDegrees(double value, const std::string& what) const {
    const double degrees = skeleton_.anglesInDegrees ? value : radToDeg(value);
    if (!std::isfinite(degrees))
      fail(what + " " + formatShortest(value) + " rad is too large to express in degrees");
    return degrees;
  }
  Eigen::Vector3d anglesToDegrees(const Eigen::Vector3d& values, const std::string& what) const {
    return Eigen::Vector3d(angleToDegrees(values.x(), what), angleToDegrees(values.y(), what),
                           angleToDegrees(values.z(), what));
  }

  void parseRoot(const std::vector<std::string_view>& tokens) {
    const std::string key = lower(tokens[0]);
    if (key == "order") {
      // A bare 'order' is a root without channels (a fixed root, as a BVH whose ROOT has
      // CHANNELS 0 converts to).
      if (tokens.size() > 7) fail("root 'order' lists more than 6 channels");
      skeleton_.rootOrder.clear();
      std::set<Dof> seen;
      for (size_t t = 1; t < tokens.size(); ++t) {
        Dof dof;
        if (!parseDof(tokens[t], dof))
          fail("unknown root channel '" + std::string(tokens[t]) + "'");
        if (!seen.insert(dof).second)
          fail("root channel '" + std::string(tokens[t]) + "' listed twice");
        skeleton_.rootOrder.push_back(dof);
      }
    } else if (key == "axis") {
      expectCount(tokens, 2, "rotation order");
      skeleton_.rootAxisOrder = order(tokens[1]);
    } else if (key == "position") {
      expectCount(tokens, 4, "numbers");
      skeleton_.rootPosition = vector3(tokens, 1, "root position");
    } else if (key == "orientation") {
      expectCount(tokens, 4, "numbers");
      skeleton_.rootOrientationDegrees =
          anglesToDegrees(vector3(tokens, 1, "root orientation"), "root orientation");
    } else {
      fail("unknown root keyword '" + std::string(tokens[0]) + "'");
    }
  }

  void parseBoneLine(const std::vector<std::string_view>& tokens) {
    const std::string key = lower(tokens[0]);
    if (pendingLimits_ > 0) {
      if (key != "limits" && tokens[0].front() == '(') {
        parseLimitTokens(tokens, 0);
        return;
      }
      fail("bone '" + bone_.name + "' has " + std::to_string(bone_.dofs.size()) +
           " dofs but only " + std::to_string(bone_.limits.size()) + " limits");
    }
    if (key == "begin") {
      if (inBone_) fail("'begin' inside bone '" + bone_.name + "' (missing 'end')");
      if (skeleton_.bones.size() >= kMaxBones)
        fail("more than " + std::to_string(kMaxBones) + " bones");
      inBone_ = true;
      bone_ = AsfBone();
      boneStartLine_ = line();
      sawDirection_ = sawLength_ = sawName_ = false;
      return;
    }
    if (!inBone_) fail("'" + std::string(tokens[0]) + "' outside a 'begin' ... 'end' bone block");
    if (key == "end") {
      finishBone();
    } else if (key == "id") {
      expectCount(tokens, 2, "value");
      bone_.id = static_cast<int>(reader_.toInteger(tokens[1], line(), "bone id"));
    } else if (key == "name") {
      expectCount(tokens, 2, "value");
      bone_.name = std::string(tokens[1]);
      sawName_ = true;
    } else if (key == "direction") {
      expectCount(tokens, 4, "numbers");
      bone_.direction = vector3(tokens, 1, "direction");
      sawDirection_ = true;
    } else if (key == "length") {
      expectCount(tokens, 2, "value");
      bone_.length = number(tokens[1], "length");
      if (bone_.length < 0) fail("negative bone length");
      sawLength_ = true;
    } else if (key == "axis") {
      expectCount(tokens, 5, "values (three angles and a rotation order)");
      bone_.axisDegrees = anglesToDegrees(vector3(tokens, 1, "axis angle"), "axis angle");
      bone_.axisOrder = order(tokens[4]);
    } else if (key == "dof") {
      if (tokens.size() < 2 || tokens.size() > 7) fail("'dof' needs 1 to 6 degrees of freedom");
      std::set<Dof> seen;
      for (size_t t = 1; t < tokens.size(); ++t) {
        Dof dof;
        if (lower(tokens[t]) == "l") fail("dof 'l' (bone stretching) is not supported");
        if (!parseDof(tokens[t], dof)) fail("unknown dof '" + std::string(tokens[t]) + "'");
        if (!seen.insert(dof).second) fail("dof '" + std::string(tokens[t]) + "' listed twice");
        bone_.dofs.push_back(dof);
      }
    } else if (key == "limits") {
      if (bone_.dofs.empty()) fail("'limits' before 'dof' in bone '" + bone_.name + "'");
      if (!bone_.limits.empty()) fail("second 'limits' in bone '" + bone_.name + "'");
      pendingLimits_ = bone_.dofs.size();
      parseLimitTokens(tokens, 1);
    } else if (key == "bodymass" || key == "cofmass") {
      // Present in some ASF exports; not used by kinematics.
    } else {
      fail("unknown bone keyword '" + std::string(tokens[0]) + "'");
    }
  }

  // Limits are "(min max)" pairs, possibly spread over several lines, with or without
  // spaces next to the parentheses; "inf" is allowed here (and only here).
  void parseLimitTokens(const std::vector<std::string_view>& tokens, size_t first) {
    std::string joined;
    for (size_t t = first; t < tokens.size(); ++t) {
      joined += ' ';
      joined += tokens[t];
    }
    if (std::count(joined.begin(), joined.end(), '(') !=
        std::count(joined.begin(), joined.end(), ')'))
      fail("unbalanced parentheses in limits");
    std::replace(joined.begin(), joined.end(), '(', ' ');
    std::replace(joined.begin(), joined.end(), ')', ' ');
    const auto values = TextReader::tokens(joined);
    if (values.size() % 2 != 0) fail("limits must come in (min max) pairs");
    for (size_t v = 0; v < values.size(); v += 2) {
      if (pendingLimits_ == 0) fail("more limits than dofs in bone '" + bone_.name + "'");
      const double low = limitValue(values[v]), high = limitValue(values[v + 1]);
      if (low > high)
        fail("limit minimum " + std::string(values[v]) + " exceeds maximum " +
             std::string(values[v + 1]));
      const bool rotation = isRotation(bone_.dofs[bone_.limits.size()]);
      // Infinite limits stay infinite; finite ones must stay finite in degrees.
      auto toDegrees = [&](double value) {
        return rotation && std::isfinite(value) ? angleToDegrees(value, "limit") : value;
      };
      bone_.limits.emplace_back(toDegrees(low), toDegrees(high));
      --pendingLimits_;
    }
  }

  double limitValue(std::string_view token) const {
    const std::string text = lower(token);
    if (text == "inf" || text == "+inf") return HUGE_VAL;
    if (text == "-inf") return -HUGE_VAL;
    return number(token, "limit");
  }

  void finishBone() {
    if (!sawName_) fail("bone starting at line " + std::to_string(boneStartLine_) + " has no name");
    if (!sawDirection_) fail("bone '" + bone_.name + "' has no direction");
    if (!sawLength_) fail("bone '" + bone_.name + "' has no length");
    // Scaled by its largest entry first: the plain norm of (1e308, 1e308, 1e308) overflows to
    // inf, which would turn the direction into zero and the bone into a point.
    const double largest = bone_.direction.cwiseAbs().maxCoeff();
    if (largest > 0) {
      bone_.direction /= largest;
      bone_.direction.normalize();
    } else if (bone_.length > 0) {
      fail("bone '" + bone_.name + "' has a zero direction vector");
    }
    if (bone_.name == "root") fail("a bone may not be called 'root'");
    // The dofs give the rotation sequence; `axis` orients the bone's local frame. With zero
    // axis angles the frame is the global one whatever the axis order, so the dofs' sequence
    // can take its place; otherwise both must agree (MotionLab composes both in one order).
    const std::vector<int> sequence = rotationSequence(bone_.dofs);
    if (!agrees(sequence, bone_.axisOrder)) {
      if (!bone_.axisDegrees.isZero())
        fail("bone '" + bone_.name + "' rotates in dof order " + sequenceText(sequence) +
             " but orients its axis in order " + rotationOrderName(bone_.axisOrder) +
             " with non-zero angles; MotionLab cannot pose such a bone as the specification "
             "does");
      bone_.axisOrder = orderOf(sequence);
    }
    if (boneIndex_.count(bone_.name)) fail("bone name '" + bone_.name + "' used twice");
    if (!bone_.limits.empty() && bone_.limits.size() != bone_.dofs.size())
      fail("bone '" + bone_.name + "' has " + std::to_string(bone_.dofs.size()) + " dofs but " +
           std::to_string(bone_.limits.size()) + " limits");
    boneIndex_[bone_.name] = static_cast<int>(skeleton_.bones.size());
    skeleton_.bones.push_back(std::move(bone_));
    inBone_ = false;
  }

  void parseHierarchyLine(const std::vector<std::string_view>& tokens) {
    const std::string key = lower(tokens[0]);
    if (key == "begin" && tokens.size() == 1) {
      inHierarchyBlock_ = true;
      return;
    }
    if (key == "end" && tokens.size() == 1) {
      inHierarchyBlock_ = false;
      return;
    }
    if (tokens.size() < 2) fail("hierarchy line needs a parent and at least one child");
    const std::string parentName(tokens[0]);
    int parent = -1;
    if (parentName != "root") {
      const auto found = boneIndex_.find(parentName);
      if (found == boneIndex_.end()) fail("unknown bone '" + parentName + "' in :hierarchy");
      parent = found->second;
    }
    for (size_t t = 1; t < tokens.size(); ++t) {
      const std::string childName(tokens[t]);
      const auto found = boneIndex_.find(childName);
      if (found == boneIndex_.end()) fail("unknown bone '" + childName + "' in :hierarchy");
      AsfBone& child = skeleton_.bones[static_cast<size_t>(found->second)];
      if (attached_.count(found->second))
        fail("bone '" + childName + "' has two parents in :hierarchy");
      attached_.insert(found->second);
      child.parent = parent;
      (parent < 0 ? skeleton_.rootChildren : skeleton_.bones[static_cast<size_t>(parent)].children)
          .push_back(found->second);
    }
  }

  void finishHierarchy() {
    for (size_t b = 0; b < skeleton_.bones.size(); ++b)
      if (!attached_.count(static_cast<int>(b)))
        failAt(hierarchyLine_,
               "bone '" + skeleton_.bones[b].name + "' is not attached in :hierarchy");
    // Every bone must be reachable from the root (no cycles).
    std::vector<int> stack(skeleton_.rootChildren);
    size_t reached = 0;
    while (!stack.empty()) {
      const int b = stack.back();
      stack.pop_back();
      if (++reached > skeleton_.bones.size()) break;
      for (int child : skeleton_.bones[static_cast<size_t>(b)].children) stack.push_back(child);
    }
    if (reached != skeleton_.bones.size()) failAt(hierarchyLine_, ":hierarchy contains a cycle");
  }

  TextReader reader_;
  AsfSkeleton skeleton_;
  size_t lineIndex_ = 0;
  AsfBone bone_;
  bool inBone_ = false, sawDirection_ = false, sawLength_ = false, sawName_ = false;
  bool inHierarchyBlock_ = false;
  int boneStartLine_ = 0, hierarchyLine_ = 0;
  size_t pendingLimits_ = 0;
  std::map<std::string, int> boneIndex_;
  std::set<int> attached_;
};

std::string upper(std::string text) {
  for (char& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return text;
}

std::string vectorText(const Eigen::Vector3d& v) {
  return formatShortest(v.x()) + " " + formatShortest(v.y()) + " " + formatShortest(v.z());
}

std::string limitText(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return formatShortest(value);
}

}  // namespace

AsfSkeleton readAsf(const std::string& path) { return AsfParser(path).parse(); }

void writeAsf(std::ostream& out, const AsfSkeleton& skeleton) {
  // A file a specification reader would pose differently is not written at all.
  if (!agrees(rotationSequence(skeleton.rootOrder), skeleton.rootAxisOrder))
    throw std::invalid_argument(
        "ASF writer: the root's order line lists its rotations in a "
        "different sequence than it composes them (" +
        rotationOrderName(skeleton.rootAxisOrder) + ")");
  for (const AsfBone& bone : skeleton.bones)
    if (!agrees(rotationSequence(bone.dofs), bone.axisOrder))
      throw std::invalid_argument("ASF writer: bone '" + bone.name + "' lists its dofs as " +
                                  sequenceText(rotationSequence(bone.dofs)) +
                                  " but composes them in order " +
                                  rotationOrderName(bone.axisOrder));
  out << "# ASF written by MotionLab\n";
  out << ":version " << (skeleton.version.empty() ? "1.10" : skeleton.version) << "\n";
  out << ":name " << (skeleton.name.empty() ? "MotionLab" : skeleton.name) << "\n";
  // Values in memory are degrees, so that is the unit written.
  out << ":units\n  mass " << formatShortest(skeleton.massUnit) << "\n  length "
      << formatShortest(skeleton.lengthUnit) << "\n  angle deg\n";
  out << ":documentation\n";
  std::istringstream documentation(skeleton.documentation);
  for (std::string line; std::getline(documentation, line);) {
    const auto tokens = TextReader::tokens(line);
    if (!tokens.empty() && tokens[0].front() == ':') line = " " + line;  // would start a section
    out << "  " << line << "\n";
  }
  out << ":root\n  order";
  for (Dof dof : skeleton.rootOrder) out << " " << upper(dofName(dof));
  out << "\n  axis " << rotationOrderName(skeleton.rootAxisOrder) << "\n";
  out << "  position " << vectorText(skeleton.rootPosition) << "\n";
  out << "  orientation " << vectorText(skeleton.rootOrientationDegrees) << "\n";
  out << ":bonedata\n";
  for (size_t b = 0; b < skeleton.bones.size(); ++b) {
    const AsfBone& bone = skeleton.bones[b];
    out << "  begin\n";
    out << "    id " << (bone.id > 0 ? bone.id : static_cast<int>(b) + 1) << "\n";
    out << "    name " << bone.name << "\n";
    out << "    direction " << vectorText(bone.direction) << "\n";
    out << "    length " << formatShortest(bone.length) << "\n";
    out << "    axis " << vectorText(bone.axisDegrees) << " " << rotationOrderName(bone.axisOrder)
        << "\n";
    if (!bone.dofs.empty()) {
      out << "    dof";
      for (Dof dof : bone.dofs) out << " " << dofName(dof);
      out << "\n";
    }
    for (size_t l = 0; l < bone.limits.size(); ++l)
      out << (l == 0 ? "    limits (" : "           (") << limitText(bone.limits[l].first) << " "
          << limitText(bone.limits[l].second) << ")\n";
    out << "  end\n";
  }
  out << ":hierarchy\n  begin\n";
  auto writeChildren = [&](const std::string& parent, const std::vector<int>& children) {
    if (children.empty()) return;
    out << "    " << parent;
    for (int child : children) out << " " << skeleton.bones[static_cast<size_t>(child)].name;
    out << "\n";
  };
  writeChildren("root", skeleton.rootChildren);
  for (const AsfBone& bone : skeleton.bones) writeChildren(bone.name, bone.children);
  out << "  end\n";
}

void writeAsfFile(const std::string& path, const AsfSkeleton& skeleton) {
  writeFileAtomically(path, [&](std::ostream& out) { writeAsf(out, skeleton); });
}

AmcMotion readAmc(const std::string& path, const AsfSkeleton& skeleton) {
  const TextReader reader(path);
  const auto& lines = reader.lines();
  const int channelCount = skeleton.channelCount();
  std::map<std::string, int> boneIndex;
  for (size_t b = 0; b < skeleton.bones.size(); ++b)
    boneIndex[skeleton.bones[b].name] = static_cast<int>(b);
  std::vector<int> firstChannel(skeleton.bones.size());
  for (size_t b = 0; b < skeleton.bones.size(); ++b)
    firstChannel[b] = skeleton.firstChannelOfBone(static_cast<int>(b));

  bool fileInDegrees = skeleton.anglesInDegrees;
  std::vector<Eigen::VectorXd> frames;
  AmcMotion motion;
  long long expectedFrameNumber = 0;
  int frameLine = 0;
  // Which segments (-1 = root) frame 1 specified; every later frame must specify the same.
  std::set<int> firstFrameSegments, currentSegments;

  auto closeFrame = [&](int nextLine) {
    if (frames.empty()) return;
    if (frames.size() == 1) {
      firstFrameSegments = currentSegments;
      if (firstFrameSegments.empty())
        reader.fail(frameLine, "frame " + std::to_string(expectedFrameNumber - 1) + " is empty");
    } else if (currentSegments != firstFrameSegments) {
      std::string missing;
      for (int segment : firstFrameSegments)
        if (!currentSegments.count(segment))
          missing += " " + (segment < 0 ? std::string("root")
                                        : skeleton.bones[static_cast<size_t>(segment)].name);
      reader.fail(nextLine, "frame " + std::to_string(expectedFrameNumber - 1) + " (line " +
                                std::to_string(frameLine) + ") lacks bones the first frame lists:" +
                                missing + " (truncated file?)");
    }
    currentSegments.clear();
  };

  for (size_t index = 0; index < lines.size(); ++index) {
    const int lineNumber = static_cast<int>(index) + 1;
    const auto tokens = TextReader::tokens(lines[index]);
    if (tokens.empty() || tokens[0].front() == '#') continue;
    if (tokens[0].front() == ':') {
      if (!frames.empty())
        reader.fail(lineNumber,
                    "header keyword '" + std::string(tokens[0]) + "' after the first frame");
      const std::string keyword = lower(tokens[0]);
      if (keyword == ":degrees")
        fileInDegrees = true;
      else if (keyword == ":radians")
        fileInDegrees = false;
      continue;  // :FULLY-SPECIFIED and the like carry nothing we need
    }
    const bool isFrameNumber =
        tokens.size() == 1 && std::all_of(tokens[0].begin(), tokens[0].end(), [](char c) {
          return std::isdigit(static_cast<unsigned char>(c));
        });
    if (isFrameNumber) {
      const long long number = reader.toInteger(tokens[0], lineNumber, "frame number");
      if (frames.empty()) {
        motion.firstFrameNumber = static_cast<int>(std::min<long long>(number, 1 << 30));
        if (number > (1 << 30))
          reader.fail(lineNumber, "frame number " + std::string(tokens[0]) + " is absurdly large");
      } else {
        if (number != expectedFrameNumber)
          reader.fail(lineNumber, "frame number " + std::to_string(number) + " where " +
                                      std::to_string(expectedFrameNumber) + " was expected");
      }
      closeFrame(lineNumber);
      expectedFrameNumber = number + 1;
      frames.emplace_back(Eigen::VectorXd::Zero(channelCount));
      frameLine = lineNumber;
      continue;
    }
    if (frames.empty())
      reader.fail(lineNumber, "'" + std::string(tokens[0]) + "' before the first frame number");
    const std::string name(tokens[0]);
    int segment = -1;
    const std::vector<Dof>* dofs = &skeleton.rootOrder;
    int channel = 0;
    if (name != "root") {
      const auto found = boneIndex.find(name);
      if (found == boneIndex.end())
        reader.fail(lineNumber, "unknown bone '" + name + "' (not in the skeleton)");
      segment = found->second;
      dofs = &skeleton.bones[static_cast<size_t>(segment)].dofs;
      channel = firstChannel[static_cast<size_t>(segment)];
    }
    if (tokens.size() - 1 != dofs->size())
      reader.fail(lineNumber, "bone '" + name + "' needs " + std::to_string(dofs->size()) +
                                  " values, found " + std::to_string(tokens.size() - 1));
    if (!currentSegments.insert(segment).second)
      reader.fail(lineNumber, "bone '" + name + "' appears twice in frame " +
                                  std::to_string(expectedFrameNumber - 1));
    Eigen::VectorXd& frame = frames.back();
    for (size_t d = 0; d < dofs->size(); ++d) {
      const std::string what = "value of " + name + "." + dofName((*dofs)[d]);
      double value = reader.toDouble(tokens[d + 1], lineNumber, what);
      if (isRotation((*dofs)[d]) && !fileInDegrees) {
        value = radToDeg(value);  // 57.3 x: a huge finite value in radians overflows
        if (!std::isfinite(value))
          reader.fail(lineNumber, what + " '" + std::string(tokens[d + 1]) +
                                      "' rad is too large to express in degrees");
      }
      frame[channel + static_cast<int>(d)] = value;
    }
  }
  if (frames.empty()) reader.fail(0, "no frames");
  closeFrame(static_cast<int>(lines.size()));
  motion.frames.resize(static_cast<Eigen::Index>(frames.size()), channelCount);
  for (size_t f = 0; f < frames.size(); ++f)
    motion.frames.row(static_cast<Eigen::Index>(f)) = frames[f].transpose();
  return motion;
}

void writeAmc(std::ostream& out, const AsfSkeleton& skeleton, const Eigen::MatrixXd& frames) {
  if (frames.cols() != skeleton.channelCount())
    throw std::invalid_argument("AMC writer: frames have " + std::to_string(frames.cols()) +
                                " channels, the skeleton has " +
                                std::to_string(skeleton.channelCount()));
  out << "# AMC written by MotionLab\n:FULLY-SPECIFIED\n:DEGREES\n";
  for (Eigen::Index f = 0; f < frames.rows(); ++f) {
    out << f + 1 << "\n";
    Eigen::Index channel = 0;
    auto writeSegment = [&](const std::string& name, size_t count) {
      out << name;
      for (size_t d = 0; d < count; ++d) out << " " << formatShortest(frames(f, channel++));
      out << "\n";
    };
    writeSegment("root", skeleton.rootOrder.size());
    for (const AsfBone& bone : skeleton.bones)
      if (!bone.dofs.empty()) writeSegment(bone.name, bone.dofs.size());
  }
}

namespace {

// What readAmc would refuse, refused before anything is written.
void checkAmcWritable(const AsfSkeleton& skeleton, const Eigen::MatrixXd& frames) {
  if (frames.rows() == 0)
    throw std::invalid_argument("AMC writer: no frames (an AMC file needs at least one)");
  if (skeleton.channelCount() == 0)
    throw std::invalid_argument(
        "AMC writer: the skeleton has no channels, so there is no motion "
        "to write");
  if (frames.cols() != skeleton.channelCount())
    throw std::invalid_argument("AMC writer: frames have " + std::to_string(frames.cols()) +
                                " channels, the skeleton has " +
                                std::to_string(skeleton.channelCount()));
  if (!frames.allFinite())
    throw std::invalid_argument("AMC writer: frames contain NaN or infinite values");
}

}  // namespace

void writeAmcFile(const std::string& path, const AsfSkeleton& skeleton,
                  const Eigen::MatrixXd& frames) {
  checkAmcWritable(skeleton, frames);
  writeFileAtomically(path, [&](std::ostream& out) { writeAmc(out, skeleton, frames); });
}

void writeAsfAmcFiles(const std::string& asfPath, const std::string& amcPath,
                      const AsfSkeleton& skeleton, const Eigen::MatrixXd& frames) {
  checkAmcWritable(skeleton, frames);
  writeFilesAtomically({{asfPath, [&](std::ostream& out) { writeAsf(out, skeleton); }},
                        {amcPath, [&](std::ostream& out) { writeAmc(out, skeleton, frames); }}});
}

}  // namespace motionlab
