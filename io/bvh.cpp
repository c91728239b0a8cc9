// Reading and writing Biovision .bvh files (see bvh.h).
#include "io/bvh.h"

#include <cmath>
#include <set>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/number_format.h"
#include "io/text_reader.h"

namespace motionlab {
namespace {

constexpr long long kMaxFrames = 10'000'000;
constexpr long long kMaxChannelsPerJoint = 6;
// Deeper nesting than this is not a skeleton; the limit keeps the recursive parser off the
// end of the stack on hostile input.
constexpr int kMaxDepth = 256;
// Human skeletons have tens of joints, hands and faces a few hundred: ten thousand (the ASF
// reader's limit too) is far beyond any real file and keeps a hostile one small.
constexpr size_t kMaxJoints = 10000;

std::string upper(std::string_view text) {
  std::string result(text);
  for (char& c : result) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return result;
}

bool parseChannel(std::string_view token, BvhChannel& channel) {
  static const char* const names[] = {"XPOSITION", "YPOSITION", "ZPOSITION",
                                      "XROTATION", "YROTATION", "ZROTATION"};
  const std::string name = upper(token);
  for (int c = 0; c < 6; ++c) {
    if (name == names[c]) {
      channel = static_cast<BvhChannel>(c);
      return true;
    }
  }
  return false;
}

struct Token {
  std::string_view text;
  int line;  // 1-based
};

// The hierarchy is a stream of tokens; braces are split off so that "ROOT Hips {" and
// "{" on a line of its own read the same.
std::vector<Token> tokenize(const std::vector<std::string>& lines, size_t& motionLine) {
  std::vector<Token> result;
  motionLine = lines.size();
  for (size_t l = 0; l < lines.size(); ++l) {
    const int lineNumber = static_cast<int>(l) + 1;
    const auto words = TextReader::tokens(lines[l]);
    // Everything from the MOTION line on is read line by line.
    if (!words.empty() && upper(words[0]) == "MOTION") {
      result.push_back({words[0], lineNumber});
      motionLine = l;
      return result;
    }
    for (std::string_view word : words) {
      while (!word.empty()) {
        const size_t brace = word.find_first_of("{}");
        if (brace == std::string_view::npos) {
          result.push_back({word, lineNumber});
          break;
        }
        if (brace > 0) result.push_back({word.substr(0, brace), lineNumber});
        result.push_back({word.substr(brace, 1), lineNumber});
        word.remove_prefix(brace + 1);
      }
    }
  }
  return result;
}

class BvhParser {
 public:
  explicit BvhParser(const std::string& path) : reader_(path) {}

  BvhMotion parse() {
    size_t motionLine = 0;
    tokens_ = tokenize(reader_.lines(), motionLine);
    const int lastLine = static_cast<int>(reader_.lines().size());
    if (tokens_.empty()) reader_.fail(lastLine, "file holds only white space");
    if (upper(tokens_[0].text) != "HIERARCHY")
      reader_.fail(tokens_[0].line, "expected HIERARCHY, found '" + std::string(tokens_[0].text) +
                                        "' (not a BVH file?)");
    next_ = 1;
    if (atEnd()) reader_.fail(tokens_[0].line, "file ends after HIERARCHY (truncated?)");
    const Token& rootToken = take();
    if (upper(rootToken.text) != "ROOT")
      reader_.fail(rootToken.line,
                   "expected ROOT after HIERARCHY, found '" + std::string(rootToken.text) + "'");
    parseJoint(rootToken, -1, 0);
    if (atEnd()) reader_.fail(lastLine, "file ends before the MOTION section (truncated?)");
    const Token& after = take();
    const std::string keyword = upper(after.text);
    if (keyword == "ROOT")
      reader_.fail(after.line, "second ROOT: only one skeleton per BVH file is supported");
    if (keyword != "MOTION")
      reader_.fail(after.line,
                   "expected MOTION after the hierarchy, found '" + std::string(after.text) + "'");
    if (motionLine >= reader_.lines().size()) reader_.fail(after.line, "MOTION must start a line");
    nameEndSites();
    parseMotion(motionLine + 1);
    return std::move(motion_);
  }

 private:
  bool atEnd() const { return next_ >= tokens_.size(); }
  const Token& take() { return tokens_[next_++]; }
  const Token& peek() const { return tokens_[next_]; }
  bool onLine(int line) const { return !atEnd() && peek().line == line; }

  [[noreturn]] void failTruncated(const std::string& label) const {
    reader_.fail(static_cast<int>(reader_.lines().size()),
                 "file ends inside " + label + " (missing '}'; truncated?)");
  }

  // `keyword` is ROOT, JOINT or End (of "End Site"); it has been consumed.
  void parseJoint(const Token& keyword, int parent, int depth) {
    if (depth > kMaxDepth)
      reader_.fail(keyword.line, "joints nested more than " + std::to_string(kMaxDepth) + " deep");
    if (motion_.skeleton.joints.size() >= kMaxJoints)
      reader_.fail(keyword.line, "more than " + std::to_string(kMaxJoints) +
                                     " joints and end sites (not a skeleton)");
    BvhJoint joint;
    joint.parent = parent;
    const std::string kind = upper(keyword.text);
    if (kind == "END") {
      joint.endSite = true;
      if (!onLine(keyword.line) || upper(peek().text) != "SITE")
        reader_.fail(keyword.line, "expected 'End Site'");
      take();
    } else {
      // The name is the rest of the line up to a brace; names with spaces occur in the wild.
      while (onLine(keyword.line) && peek().text != "{" && peek().text != "}") {
        if (!joint.name.empty()) joint.name += ' ';
        joint.name += std::string(take().text);
      }
      if (joint.name.empty())
        reader_.fail(keyword.line, std::string(keyword.text) + " without a name");
      if (!explicitNames_.insert(joint.name).second)
        reader_.fail(keyword.line, "duplicate joint name '" + joint.name + "'");
    }
    const std::string label =
        joint.endSite ? "End Site of joint '" +
                            motion_.skeleton.joints[static_cast<size_t>(parent)].name + "'"
                      : "joint '" + joint.name + "'";
    if (atEnd()) failTruncated(label);
    if (peek().text != "{")
      reader_.fail(peek().line, "expected '{' after " + label + ", found '" +
                                    std::string(peek().text) + "' (missing brace?)");
    take();

    const int index = static_cast<int>(motion_.skeleton.joints.size());
    motion_.skeleton.joints.push_back(std::move(joint));
    if (parent >= 0) motion_.skeleton.joints[static_cast<size_t>(parent)].children.push_back(index);
    bool sawOffset = false, sawChannels = false;
    const int openLine = tokens_[next_ - 1].line;
    for (;;) {
      if (atEnd()) failTruncated(label);
      const Token& token = take();
      const std::string word = upper(token.text);
      BvhJoint& current = motion_.skeleton.joints[static_cast<size_t>(index)];
      if (word == "}") {
        if (!sawOffset)
          reader_.fail(token.line,
                       label + " (opened on line " + std::to_string(openLine) + ") has no OFFSET");
        return;
      }
      if (word == "OFFSET") {
        if (sawOffset) reader_.fail(token.line, "second OFFSET in " + label);
        sawOffset = true;
        for (int axis = 0; axis < 3; ++axis) {
          if (!onLine(token.line)) reader_.fail(token.line, "OFFSET needs 3 numbers");
          current.offset[axis] = reader_.toDouble(take().text, token.line, "OFFSET value");
        }
        if (onLine(token.line) && peek().text != "{" && peek().text != "}")
          reader_.fail(token.line, "OFFSET has more than 3 numbers");
      } else if (word == "CHANNELS") {
        if (current.endSite) reader_.fail(token.line, "an End Site cannot have CHANNELS");
        if (sawChannels) reader_.fail(token.line, "second CHANNELS in " + label);
        sawChannels = true;
        parseChannels(token, current);
      } else if (word == "JOINT" || word == "END") {
        if (current.endSite) reader_.fail(token.line, "an End Site cannot have children");
        parseJoint(token, index, depth + 1);
      } else if (word == "MOTION" || word == "ROOT") {
        reader_.fail(token.line, std::string(token.text) + " inside " + label +
                                     " (opened on line " + std::to_string(openLine) +
                                     "): missing '}'");
      } else if (word == "{") {
        reader_.fail(token.line, "unexpected '{' in " + label);
      } else {
        reader_.fail(token.line, "unknown keyword '" + std::string(token.text) + "' in " + label);
      }
    }
  }

  // The count and the names must be on the CHANNELS line (every exporter writes them so);
  // that is what lets a wrong count be reported as such rather than as a stray keyword.
  void parseChannels(const Token& keyword, BvhJoint& joint) {
    if (!onLine(keyword.line)) reader_.fail(keyword.line, "CHANNELS without a count");
    const long long count = reader_.toInteger(take().text, keyword.line, "CHANNELS count");
    if (count < 0)
      reader_.fail(keyword.line, "CHANNELS count " + std::to_string(count) + " is negative");
    if (count > kMaxChannelsPerJoint)
      reader_.fail(keyword.line, "CHANNELS count " + std::to_string(count) + " is more than 6");
    std::vector<Token> names;
    while (onLine(keyword.line) && peek().text != "{" && peek().text != "}")
      names.push_back(take());
    if (static_cast<long long>(names.size()) != count)
      reader_.fail(keyword.line, "CHANNELS count is " + std::to_string(count) + " but " +
                                     std::to_string(names.size()) + " channel names follow");
    for (const Token& name : names) {
      BvhChannel channel{};
      if (!parseChannel(name.text, channel))
        reader_.fail(
            keyword.line,
            "unknown channel '" + std::string(name.text) +
                "' (expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation)");
      for (BvhChannel seen : joint.channels)
        if (seen == channel)
          reader_.fail(keyword.line, "channel '" + std::string(name.text) + "' listed twice");
      joint.channels.push_back(channel);
    }
  }

  // End Sites are named after their parent; a suffix keeps the name unique when a file
  // already uses "<parent>_End" for a real joint or a joint has several End Sites.
  void nameEndSites() {
    std::set<std::string> used = explicitNames_;
    for (BvhJoint& joint : motion_.skeleton.joints) {
      if (!joint.endSite) continue;
      const std::string base =
          motion_.skeleton.joints[static_cast<size_t>(joint.parent)].name + "_End";
      std::string name = base;
      for (int suffix = 2; used.count(name) > 0; ++suffix) name = base + std::to_string(suffix);
      used.insert(name);
      joint.name = name;
    }
  }

  // Splits "Frames: 10", "Frames:10" and "Frames : 10" alike into label and value.
  static std::vector<std::string_view> motionHeader(const std::string& line) {
    std::vector<std::string_view> parts;
    std::string_view rest(line);
    for (std::string_view token : TextReader::tokens(rest)) {
      const size_t colon = token.find(':');
      if (colon == std::string_view::npos) {
        parts.push_back(token);
      } else {
        if (colon > 0) parts.push_back(token.substr(0, colon));
        parts.push_back(":");
        if (colon + 1 < token.size()) parts.push_back(token.substr(colon + 1));
      }
    }
    return parts;
  }

  // Finds the next non-blank line at or after `l`; returns lines.size() at the end.
  size_t skipBlank(size_t l) const {
    const auto& lines = reader_.lines();
    while (l < lines.size() && TextReader::tokens(lines[l]).empty()) ++l;
    return l;
  }

  void parseMotion(size_t firstLine) {
    const auto& lines = reader_.lines();
    const int lastLine = static_cast<int>(lines.size());
    // The MOTION keyword must stand alone on its line.
    if (TextReader::tokens(lines[firstLine - 1]).size() != 1)
      reader_.fail(static_cast<int>(firstLine), "MOTION must be on a line of its own");
    const int channels = motion_.skeleton.channelCount();

    size_t l = skipBlank(firstLine);
    if (l >= lines.size())
      reader_.fail(lastLine, "file ends after MOTION (missing 'Frames:'; truncated?)");
    auto parts = motionHeader(lines[l]);
    int lineNumber = static_cast<int>(l) + 1;
    if (parts.size() != 3 || upper(parts[0]) != "FRAMES" || parts[1] != ":")
      reader_.fail(lineNumber, "expected 'Frames: <count>'");
    const long long frameCount = reader_.toInteger(parts[2], lineNumber, "Frames count");
    if (frameCount < 0)
      reader_.fail(lineNumber, "Frames count " + std::to_string(frameCount) + " is negative");
    if (frameCount > kMaxFrames)
      reader_.fail(lineNumber, "Frames count " + std::to_string(frameCount) +
                                   " is more than the limit of " + std::to_string(kMaxFrames));
    const int framesLine = lineNumber;

    l = skipBlank(l + 1);
    if (l >= lines.size())
      reader_.fail(lastLine, "file ends after 'Frames:' (missing 'Frame Time:'; truncated?)");
    parts = motionHeader(lines[l]);
    lineNumber = static_cast<int>(l) + 1;
    if (parts.size() != 4 || upper(parts[0]) != "FRAME" || upper(parts[1]) != "TIME" ||
        parts[2] != ":")
      reader_.fail(lineNumber, "expected 'Frame Time: <seconds>'");
    motion_.frameTime = reader_.toDouble(parts[3], lineNumber, "Frame Time");
    if (motion_.frameTime <= 0.0)
      reader_.fail(lineNumber, "Frame Time " + std::string(parts[3]) + " is not positive");

    // Frame lines are the non-blank lines that follow; count them before allocating so that
    // a huge Frames: on a short file fails without reserving memory for it.
    std::vector<size_t> frameLines;
    for (size_t f = skipBlank(l + 1); f < lines.size(); f = skipBlank(f + 1))
      frameLines.push_back(f);
    if (channels == 0) {
      // Frames without channels are empty lines, which cannot be told from blank ones.
      if (!frameLines.empty())
        reader_.fail(static_cast<int>(frameLines[0]) + 1,
                     "values in the MOTION section, but the hierarchy has no channels");
      if (frameCount > 0)
        reader_.fail(framesLine, "'Frames: " + std::to_string(frameCount) +
                                     "' but the hierarchy has no channels to animate");
      motion_.frames.resize(frameCount, 0);
      return;
    }
    if (static_cast<long long>(frameLines.size()) < frameCount)
      reader_.fail(lastLine, "file ends after " + std::to_string(frameLines.size()) +
                                 " frames, but 'Frames:' on line " + std::to_string(framesLine) +
                                 " announces " + std::to_string(frameCount) + " (truncated?)");
    if (static_cast<long long>(frameLines.size()) > frameCount)
      reader_.fail(static_cast<int>(frameLines[static_cast<size_t>(frameCount)]) + 1,
                   "more frame lines than the " + std::to_string(frameCount) +
                       " announced by 'Frames:' on line " + std::to_string(framesLine));

    motion_.frames.resize(frameCount, channels);
    for (long long f = 0; f < frameCount; ++f) {
      const int frameLine = static_cast<int>(frameLines[static_cast<size_t>(f)]) + 1;
      const auto values = TextReader::tokens(lines[frameLines[static_cast<size_t>(f)]]);
      if (static_cast<int>(values.size()) != channels)
        reader_.fail(frameLine, "frame " + std::to_string(f + 1) + " has " +
                                    std::to_string(values.size()) + " values, the hierarchy has " +
                                    std::to_string(channels) + " channels");
      for (int c = 0; c < channels; ++c)
        motion_.frames(f, c) = reader_.toDouble(values[static_cast<size_t>(c)], frameLine, "value");
    }
  }

  TextReader reader_;
  std::vector<Token> tokens_;
  size_t next_ = 0;
  std::set<std::string> explicitNames_;
  BvhMotion motion_;
};

// A name the reader would give back unchanged: non-empty, no braces, no leading, trailing
// or doubled white space, no tabs or line breaks.
bool writableName(const std::string& name) {
  if (name.empty() || name.front() == ' ' || name.back() == ' ') return false;
  if (name.find_first_of("{}\t\r\n\v\f") != std::string::npos) return false;
  return name.find("  ") == std::string::npos;
}

void checkWritable(const BvhMotion& motion) {
  const auto& joints = motion.skeleton.joints;
  if (joints.empty()) throw std::invalid_argument("BVH writer: the skeleton has no joints");
  if (joints[0].parent != -1 || joints[0].endSite)
    throw std::invalid_argument("BVH writer: joints[0] must be the root joint");
  // Frame columns follow joint order, and the file lists joints depth first, so the joints
  // must already be in the depth-first order of their children lists.
  std::vector<int> order;
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    if (order.size() > joints.size()) break;  // a cycle; reported below
    order.push_back(j);
    const auto& children = joints[static_cast<size_t>(j)].children;
    for (auto child = children.rbegin(); child != children.rend(); ++child) {
      if (*child < 0 || static_cast<size_t>(*child) >= joints.size())
        throw std::invalid_argument("BVH writer: joint '" + joints[static_cast<size_t>(j)].name +
                                    "' has a child index out of range");
      stack.push_back(*child);
    }
  }
  for (size_t j = 0; j < joints.size(); ++j) {
    const BvhJoint& joint = joints[j];
    if (order.size() != joints.size() || order[j] != static_cast<int>(j) ||
        (j > 0 && (joint.parent < 0 || static_cast<size_t>(joint.parent) >= j)))
      throw std::invalid_argument(
          "BVH writer: joints are not in depth-first order of their children lists");
    if (!joint.endSite && !writableName(joint.name))
      throw std::invalid_argument("BVH writer: joint name '" + joint.name +
                                  "' cannot be written to a BVH file");
    for (int child : joint.children)
      if (joints[static_cast<size_t>(child)].parent != static_cast<int>(j))
        throw std::invalid_argument(
            "BVH writer: joint '" + joints[static_cast<size_t>(child)].name +
            "' is listed as a child of '" + joint.name + "' but has another parent");
    if (joint.endSite && (!joint.channels.empty() || !joint.children.empty()))
      throw std::invalid_argument("BVH writer: End Site '" + joint.name +
                                  "' has channels or children");
    if (joint.channels.size() > 6)
      throw std::invalid_argument("BVH writer: joint '" + joint.name +
                                  "' has more than 6 channels");
    if (!joint.offset.allFinite())
      throw std::invalid_argument("BVH writer: joint '" + joint.name + "' has a non-finite OFFSET");
  }
  if (motion.frames.cols() != motion.skeleton.channelCount())
    throw std::invalid_argument("BVH writer: frames have " + std::to_string(motion.frames.cols()) +
                                " columns, the skeleton has " +
                                std::to_string(motion.skeleton.channelCount()) + " channels");
  if (!motion.frames.allFinite())
    throw std::invalid_argument("BVH writer: frames contain NaN or infinite values");
  if (!std::isfinite(motion.frameTime) || motion.frameTime <= 0.0)
    throw std::invalid_argument("BVH writer: frame time must be a positive number");
}

void writeJoint(std::ostream& out, const BvhSkeleton& skeleton, int index, int depth) {
  const BvhJoint& joint = skeleton.joints[static_cast<size_t>(index)];
  const std::string indent(static_cast<size_t>(depth), '\t');
  if (joint.endSite)
    out << indent << "End Site\n";
  else
    out << indent << (joint.parent < 0 ? "ROOT " : "JOINT ") << joint.name << "\n";
  out << indent << "{\n";
  out << indent << "\tOFFSET " << formatShortest(joint.offset.x()) << " "
      << formatShortest(joint.offset.y()) << " " << formatShortest(joint.offset.z()) << "\n";
  if (!joint.endSite) {
    out << indent << "\tCHANNELS " << joint.channels.size();
    for (BvhChannel channel : joint.channels) out << " " << bvhChannelName(channel);
    out << "\n";
  }
  for (int child : joint.children) writeJoint(out, skeleton, child, depth + 1);
  out << indent << "}\n";
}

}  // namespace

BvhMotion readBvh(const std::string& path) { return BvhParser(path).parse(); }

// Numbers are written as the shortest text that reads back to the same double, so
// read -> write -> read is exact (stronger than the 1e-6 needed for FK agreement) while
// "0.5" stays "0.5"; std::to_chars also ignores the C locale that a Qt application sets.
void writeBvh(std::ostream& out, const BvhMotion& motion) {
  checkWritable(motion);
  out << "HIERARCHY\n";
  writeJoint(out, motion.skeleton, 0, 0);
  out << "MOTION\n";
  out << "Frames: " << motion.frames.rows() << "\n";
  out << "Frame Time: " << formatShortest(motion.frameTime) << "\n";
  std::string line;
  for (Eigen::Index f = 0; f < motion.frames.rows(); ++f) {
    line.clear();
    for (Eigen::Index c = 0; c < motion.frames.cols(); ++c) {
      if (c > 0) line += ' ';
      line += formatShortest(motion.frames(f, c));
    }
    line += '\n';
    out << line;
  }
}

void writeBvhFile(const std::string& path, const BvhMotion& motion) {
  checkWritable(motion);  // before creating anything, so a bad motion leaves no file
  writeFileAtomically(path, [&motion](std::ostream& out) { writeBvh(out, motion); });
}

}  // namespace motionlab
