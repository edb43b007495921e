// bare_me_track: tracks one line or one ellipse through a numbered image sequence with
// plain ViSP moving edges (vpMeLine, vpMeEllipse), set as ViSP 3.5.0's own tutorials set
// them (tutorial-me-line-tracker, tutorial-me-ellipse-tracker: range 25, threshold 15000,
// sample step 10 — pixels for a line, degrees for an ellipse — other vpMe settings at their
// defaults), from given init points, with no prediction, no gating and no re-detection.
// It is the baseline `primservo-harness compare-trackers` sets primservo against; it is
// not part of primservo.
//
//   bare_me_track line    --images 'dir/image.%04d.pgm' --init u1,v1,u2,v2 [--first N] [--last N] [--step N]
//   bare_me_track ellipse --images 'dir/image.%04d.pgm' --init u1,v1,...,u5,v5 [--first N] [--step N]
//
// Prints CSV on stdout, one row per frame read: line `frame,tracked,u1,v1,u2,v2` (two
// points of the tracked line, pixels), ellipse `frame,tracked,u,v,n20,n11,n02` (centre
// and mu_ij / area in pixels, vpMeEllipse::get_nij). After a failed track() every
// later row has tracked = 0 (bare ViSP does not recover). Exit 2 on bad input.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <visp3/core/vpException.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/io/vpImageIo.h>
#include <visp3/me/vpMe.h>
#include <visp3/me/vpMeEllipse.h>
#include <visp3/me/vpMeLine.h>

namespace {

std::string frameName(const std::string &pattern, int k) {
  std::vector<char> buffer(pattern.size() + 32);
  std::snprintf(buffer.data(), buffer.size(), pattern.c_str(), k);
  return buffer.data();
}

/// The tutorials' settings (ViSP 3.5.0 tutorial-me-line-tracker.cpp, tutorial-me-ellipse-tracker.cpp).
void tutorialSettings(vpMe &me, int range, double threshold, double sample_step) {
  me.setRange(static_cast<unsigned>(range));
  me.setThreshold(threshold);
  me.setSampleStep(sample_step);
}

int fail(const std::string &what) {
  std::cerr << "bare_me_track: error: " << what << "\n";
  return 2;
}

}  // namespace

int main(int argc, char **argv) {
  CLI::App app{"Track one line or ellipse with bare ViSP moving edges (the tutorials' settings)"};
  std::string kind, pattern;
  std::vector<double> init;
  int first = -1, last = -1, step = 1, range = 25;
  double threshold = 15000, sample_step = 10;
  app.add_option("kind", kind, "line or ellipse")->required()->check(CLI::IsMember({"line", "ellipse"}));
  app.add_option("--images", pattern, "numbered image pattern, e.g. dir/image.%04d.pgm")->required();
  app.add_option("--init", init, "u,v pixel points in the first frame: 2 for a line, 5 or more for an ellipse")
      ->required()->delimiter(',');
  app.add_option("--first", first, "first file number (default: the first that exists from 0)");
  app.add_option("--last", last, "last file number (default: up to the first missing file)");
  app.add_option("--step", step, "read every Nth file (default 1)");
  app.add_option("--range", range, "vpMe range (tutorial: 25)");
  app.add_option("--threshold", threshold, "vpMe threshold (tutorial: 15000)");
  app.add_option("--sample-step", sample_step, "vpMe sample step (tutorial: 10)");
  CLI11_PARSE(app, argc, argv);

  if (step < 1) return fail("--step: must be 1 or more, got " + std::to_string(step));
  if (init.size() % 2 != 0) return fail("--init: expected u,v pairs, got an odd count");
  std::vector<vpImagePoint> points;
  for (size_t i = 0; i < init.size(); i += 2) points.emplace_back(init[i + 1], init[i]);  // (i, j) = (v, u)
  if (kind == "line" && points.size() != 2) return fail("--init: a line takes 2 points");
  if (kind == "ellipse" && points.size() < 5) return fail("--init: an ellipse takes 5 or more points");

  int k = first;
  if (k < 0) {
    for (k = 0; k < 10 && !std::filesystem::exists(frameName(pattern, k)); ++k) {
    }
  }
  if (!std::filesystem::exists(frameName(pattern, k))) return fail("--images: no file " + frameName(pattern, k));

  vpMe me;
  tutorialSettings(me, range, threshold, sample_step);
  vpMeLine line;
  vpMeEllipse ellipse;
  line.setMe(&me);
  ellipse.setMe(&me);
  std::cout << (kind == "line" ? "frame,tracked,u1,v1,u2,v2" : "frame,tracked,u,v,n20,n11,n02") << "\n";
  bool tracking = true, started = false;
  vpImage<unsigned char> I;
  for (; (last < 0 || k <= last) && std::filesystem::exists(frameName(pattern, k)); k += step) {
    try {
      vpImageIo::read(I, frameName(pattern, k));
    } catch (const vpException &e) {
      return fail("--images: cannot read " + frameName(pattern, k) + ": " + e.getStringMessage());
    }
    if (tracking) {
      try {
        if (!started) {
          if (kind == "line")
            line.initTracking(I, points[0], points[1]);
          else
            ellipse.initTracking(I, points);
          started = true;
        } else if (kind == "line") {
          line.track(I);
        } else {
          ellipse.track(I);
        }
      } catch (const vpException &) {
        tracking = false;
      }
    }
    std::cout << k << "," << (tracking ? 1 : 0);
    if (kind == "line") {
      vpImagePoint a, b;
      if (tracking) line.getExtremities(a, b);
      std::cout << "," << a.get_u() << "," << a.get_v() << "," << b.get_u() << "," << b.get_v() << "\n";
    } else {
      const vpImagePoint c = ellipse.getCenter();
      const vpColVector n = ellipse.get_nij();
      std::cout << "," << c.get_u() << "," << c.get_v() << "," << n[0] << "," << n[1] << "," << n[2] << "\n";
    }
  }
  return 0;
}
