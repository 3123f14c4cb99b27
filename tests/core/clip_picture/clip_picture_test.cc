#include "core/clip_picture/clip_picture.h"

#include <cmath>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::clip_picture {
namespace {

using ::testing::HasSubstr;

// A minimal XML well-formedness check: every tag closes in order, attribute
// values are quoted, no stray '<' or '&' in text, one root element.
bool WellFormed(const std::string& xml, std::string* why) {
  std::vector<std::string> open;
  int roots = 0;
  size_t i = 0;
  while (i < xml.size()) {
    if (xml[i] == '&') {
      const size_t semi = xml.find(';', i);
      if (semi == std::string::npos || semi - i > 6) return *why = "bare &", false;
      i = semi + 1;
      continue;
    }
    if (xml[i] != '<') {
      ++i;
      continue;
    }
    if (xml.compare(i, 2, "<?") == 0) {
      const size_t end = xml.find("?>", i);
      if (end == std::string::npos) return *why = "unclosed <?", false;
      i = end + 2;
      continue;
    }
    const size_t end = xml.find('>', i);
    if (end == std::string::npos) return *why = "unclosed tag", false;
    std::string tag = xml.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag.find('<') != std::string::npos) return *why = "'<' inside a tag", false;
    size_t quotes = 0;
    for (char c : tag) quotes += c == '"';
    if (quotes % 2 != 0) return *why = "unbalanced quotes in <" + tag + ">", false;
    if (!tag.empty() && tag[0] == '/') {
      if (open.empty() || open.back() != tag.substr(1)) return *why = "mismatched </" + tag, false;
      open.pop_back();
      continue;
    }
    const bool self_closing = !tag.empty() && tag.back() == '/';
    const std::string name = tag.substr(0, tag.find_first_of(" /\n"));
    if (name.empty()) return *why = "empty tag name", false;
    if (open.empty()) ++roots;
    if (!self_closing) open.push_back(name);
  }
  if (!open.empty()) return *why = "unclosed <" + open.back() + ">", false;
  if (roots != 1) return *why = "root elements: " + std::to_string(roots), false;
  return true;
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Two seconds of the rest pose gliding forward along +Z and then turning.
std::vector<skeleton::GlobalPose> Glide(int frames) {
  absl::StatusOr<skeleton::Skeleton> s = skeleton::Skeleton::Create();
  EXPECT_TRUE(s.ok());
  std::vector<skeleton::GlobalPose> out;
  for (int f = 0; f < frames; ++f) {
    skeleton::Pose pose = skeleton::Pose::Rest(*s);
    pose.root_position += geometry::Vec3(0.01f * f * f / frames, 0, 0.04f * f);
    pose.local_rotations[0] = geometry::Quat(Eigen::AngleAxisf(0.01f * f, geometry::Vec3::UnitY()));
    out.push_back(skeleton::ForwardKinematics(*s, pose));
  }
  return out;
}

TEST(ClipPictureSvgTest, IsWellFormedWithOneGroupPerFigure) {
  PictureOptions options;
  options.figure_count = 7;
  options.title = "walk <seed 3> & turn";
  absl::StatusOr<std::string> svg = ClipPictureSvg(Glide(60), 30.0, options);
  ASSERT_TRUE(svg.ok()) << svg.status();
  std::string why;
  EXPECT_TRUE(WellFormed(*svg, &why)) << why;
  EXPECT_EQ(Count(*svg, "<g class=\"figure\""), 7);
  EXPECT_EQ(Count(*svg, "class=\"root-path\""), 1);
  EXPECT_THAT(*svg, HasSubstr("walk &lt;seed 3&gt; &amp; turn"));
  // First and last frames are among the figures; 60 frames at 30 fps give
  // facing ticks at 0 s and 1 s.
  EXPECT_THAT(*svg, HasSubstr("data-frame=\"0\""));
  EXPECT_THAT(*svg, HasSubstr("data-frame=\"59\""));
  EXPECT_EQ(Count(*svg, "class=\"facing\""), 2);
  // The root path has one point per frame.
  const size_t at = svg->find("class=\"root-path\"");
  const size_t points = svg->find("points=\"", at);
  const std::string list = svg->substr(points, svg->find('"', points + 8) - points);
  EXPECT_EQ(Count(list, ","), 60);
}

TEST(ClipPictureSvgTest, DrawsAtMostOneFigurePerFrame) {
  absl::StatusOr<std::string> svg = ClipPictureSvg(Glide(3), 30.0);
  ASSERT_TRUE(svg.ok()) << svg.status();
  EXPECT_EQ(Count(*svg, "<g class=\"figure\""), 3);
  std::string why;
  EXPECT_TRUE(WellFormed(*svg, &why)) << why;
}

TEST(ClipPictureSvgTest, RejectsEmptyOrBrokenClips) {
  EXPECT_THAT(ClipPictureSvg({}, 30.0).status().message(), HasSubstr("frames"));
  EXPECT_THAT(ClipPictureSvg(Glide(2), 0.0).status().message(), HasSubstr("frame_rate"));
  std::vector<skeleton::GlobalPose> frames = Glide(4);
  frames[2].positions[5].x() = std::nanf("");
  EXPECT_THAT(ClipPictureSvg(frames, 30.0).status().message(), HasSubstr("frames[2]"));
  PictureOptions options;
  options.figure_count = 0;
  EXPECT_THAT(ClipPictureSvg(Glide(2), 30.0, options).status().message(),
              HasSubstr("options.figure_count"));
}

}  // namespace
}  // namespace samp::clip_picture
