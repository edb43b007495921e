// A line a person points at may be fainter than the detector's default
// thresholds find (app/track/AutoDetect.cpp, kFaintCanny*): mbt/cube's sheet
// of paper on a white table is a step of about ten grey levels. With near
// pixels and nothing found at the default thresholds, detection looks again
// at lowered ones; without a hint it keeps to the strong edges. After a loss
// it looks there too, but only with a judge of the lost line's look that
// refuses what it cannot judge (texture makes faint edges everywhere).

#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

#include "AutoDetect.h"

namespace primservo {
namespace {

/// A light table (180) with a sheet a little lighter (194) over its left part (u < 150),
/// and a dark strip (60) on the right (u >= 330): a strong vertical edge far off.
vpImage<unsigned char> sheetOnTable() {
  vpImage<unsigned char> I(300, 400, 180);
  for (unsigned i = 0; i < I.getHeight(); ++i)
    for (unsigned j = 0; j < I.getWidth(); ++j) {
      if (j < 150) I[i][j] = 194;
      if (j >= 330) I[i][j] = 60;
    }
  return I;
}

vpImagePoint pixel(double u, double v) {
  vpImagePoint p;
  p.set_uv(u, v);
  return p;
}

TEST(DetectFaintLine, APixelOnAFaintEdgeFindsIt) {
  Detector detector(sheetOnTable());
  DetectionHint hint;
  hint.near = {pixel(155, 150)};
  hint.gate_px = 25;
  std::string description;
  nlohmann::json record;
  const TrackerSeed seed = detector.findLine(hint, description, record);
  ASSERT_EQ(seed.lines.size(), 1u);
  EXPECT_NEAR(seed.lines[0][0].get_u(), 149.5, 1.5) << description;
  EXPECT_NEAR(seed.lines[0][1].get_u(), 149.5, 1.5) << description;
  EXPECT_EQ(record.value("faint", false), true);
}

TEST(DetectFaintLine, WithoutAHintTheStrongEdgeIsTaken) {
  Detector detector(sheetOnTable());
  std::string description;
  nlohmann::json record;
  const TrackerSeed seed = detector.findLine({}, description, record);
  ASSERT_EQ(seed.lines.size(), 1u);
  EXPECT_NEAR(seed.lines[0][0].get_u(), 329.5, 1.5) << description;
  EXPECT_FALSE(record.contains("faint"));
}

TEST(DetectFaintLine, APixelWhereNoEdgeIsAtAllStillFails) {
  Detector detector(sheetOnTable());
  DetectionHint hint;
  hint.near = {pixel(240, 150)};  // 90 px from either edge
  hint.gate_px = 25;
  std::string description;
  nlohmann::json record;
  EXPECT_THROW(detector.findLine(hint, description, record), DetectionFailed);
}

/// After a loss: the sheet's edge (u = 149.5) is predicted; the strong edge lies outside the gate.
DetectionHint afterALoss() {
  DetectionHint hint;
  hint.cam = vpCameraParameters(1, 1, 0, 0);  // normalised coordinates are pixels
  ImageMeasurement predicted;
  predicted.lines = {ImageLine{150, 0}};  // u = 150
  hint.predicted = predicted;
  hint.gate_px = 40;
  hint.accept = [](const TrackerSeed &) { return true; };  // the lenient judge: what it cannot judge passes
  return hint;
}

TEST(DetectFaintLine, AfterALossAFaintEdgeIsFoundWhenALearntLookJudgesIt) {
  DetectionHint hint = afterALoss();
  int judged = 0;
  hint.accept_faint = [&judged](const TrackerSeed &) { return ++judged > 0; };
  Detector detector(sheetOnTable());
  std::string description;
  nlohmann::json record;
  const TrackerSeed seed = detector.findLine(hint, description, record);
  ASSERT_EQ(seed.lines.size(), 1u);
  EXPECT_NEAR(seed.lines[0][0].get_u(), 149.5, 1.5) << description;
  EXPECT_EQ(record.value("faint", false), true);
  EXPECT_GE(judged, 1) << "the faint candidate was taken without the strict judge";
}

TEST(DetectFaintLine, AfterALossAFaintEdgeTheLookRefusesIsNotTaken) {
  DetectionHint hint = afterALoss();
  hint.accept_faint = [](const TrackerSeed &) { return false; };
  Detector detector(sheetOnTable());
  std::string description;
  nlohmann::json record;
  EXPECT_THROW(detector.findLine(hint, description, record), DetectionFailed);
}

TEST(DetectFaintLine, AfterALossWithNoLearntLookFaintEdgesAreNotSearched) {
  const DetectionHint hint = afterALoss();  // no accept_faint
  Detector detector(sheetOnTable());
  std::string description;
  nlohmann::json record;
  EXPECT_THROW(detector.findLine(hint, description, record), DetectionFailed);
}

TEST(DetectFaintLine, AfterALossAFaintEdgeBeyondTheFaintGateIsNotTaken) {
  DetectionHint hint = afterALoss();
  hint.accept_faint = [](const TrackerSeed &) { return true; };
  ImageMeasurement predicted;
  predicted.lines = {ImageLine{175, 0}};  // 25 px from the sheet's edge
  hint.predicted = predicted;
  hint.gate_px = 40;       // the strong candidates' gate, grown with the prediction's uncertainty
  hint.faint_gate_px = 15;  // the faint ones' stays narrow
  Detector detector(sheetOnTable());
  std::string description;
  nlohmann::json record;
  EXPECT_THROW(detector.findLine(hint, description, record), DetectionFailed);
  hint.faint_gate_px = 30;
  EXPECT_NO_THROW(detector.findLine(hint, description, record));
}

TEST(DetectFaintLine, AFaintSearchThatFailsLeavesNoFaintEdgeForTheNextSearch) {
  Detector detector(sheetOnTable());
  DetectionHint judged = afterALoss();
  judged.accept_faint = [](const TrackerSeed &) { return false; };
  std::string description;
  nlohmann::json record;
  EXPECT_THROW(detector.findLine(judged, description, record), DetectionFailed);
  // The same frame searched again with a hint that allows no faint edge (a
  // lenient judge, as where no look was learnt): the sheet's edge must not be
  // among the candidates left over from the search before.
  const DetectionHint lenient = afterALoss();
  EXPECT_THROW(detector.findLine(lenient, description, record), DetectionFailed);
}

}  // namespace
}  // namespace primservo
