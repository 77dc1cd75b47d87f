#include "synth/sensor.h"

#include <catch2/catch.hpp>

#include "synth/background.h"

namespace ellitrack::synth {
namespace {

TEST_CASE("sensor noise has the asked sigma and zero mean, and is deterministic") {
  const cv::Mat grey(200, 300, CV_8UC3, cv::Scalar::all(100));
  const cv::Mat a = ApplySensor(grey, {0.0, 3.0}, 11), b = ApplySensor(grey, {0.0, 3.0}, 11),
                c = ApplySensor(grey, {0.0, 3.0}, 12);
  CHECK(cv::norm(a, b, cv::NORM_INF) == 0);
  CHECK(cv::norm(a, c, cv::NORM_INF) > 0);
  cv::Mat d;
  a.convertTo(d, CV_64FC3);
  d -= cv::Scalar::all(100);
  cv::Scalar mean, sd;
  cv::meanStdDev(d.reshape(1), mean, sd);
  CHECK(std::abs(mean[0]) < 0.05);
  // Rounding adds 1/12 to the variance.
  CHECK(sd[0] == Approx(std::sqrt(9.0 + 1.0 / 12.0)).epsilon(0.02));
  CHECK(cv::norm(ApplySensor(grey, {0.0, 0.0}, 1), grey, cv::NORM_INF) == 0);
  CHECK_THROWS(ApplySensor(grey, {-1.0, 0.0}, 1));
  CHECK_THROWS(ApplySensor(grey, {0.0, std::nan("")}, 1));
}

TEST_CASE("sensor blur is a Gaussian of the asked sigma") {
  cv::Mat impulse(41, 41, CV_8UC3, cv::Scalar::all(0));
  impulse.at<cv::Vec3b>(20, 20) = cv::Vec3b(255, 255, 255);
  // Spread an edge instead of an impulse to stay clear of 8-bit rounding.
  cv::Mat edge(41, 41, CV_8UC3, cv::Scalar::all(0));
  edge(cv::Rect(20, 0, 21, 41)).setTo(cv::Scalar::all(200));
  const cv::Mat e = ApplySensor(edge, {1.5, 0.0}, 1);
  // Erf profile: at one sigma left of the edge (pixel 20 is the first bright one,
  // the edge at 19.5), 200 * (1 - Phi(1 + 0.5/1.5)) ...
  const auto phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  for (int x = 15; x <= 24; ++x) {
    const double expected = 200.0 * phi((x - 19.5) / 1.5);
    CHECK(std::abs(e.at<cv::Vec3b>(20, x)[1] - expected) < 2.5);
  }
  const cv::Mat i = ApplySensor(impulse, {1.0, 0.0}, 1);
  CHECK(i.at<cv::Vec3b>(20, 20)[0] < 60);  // 255 / (2 pi) = 40.6
  CHECK(i.at<cv::Vec3b>(20, 20)[0] > 30);
}

TEST_CASE("the background is dim, low-contrast, smooth and deterministic") {
  const Background b{0.12, 0.04, 16, 3};
  const cv::Mat a = BackgroundImage(b, 160, 120, 0), same = BackgroundImage(b, 160, 120, 0),
                other = BackgroundImage(b, 160, 120, 1);
  CHECK(cv::norm(a, same, cv::NORM_INF) == 0);
  CHECK(cv::norm(a, other, cv::NORM_INF) > 0);
  double lo, hi;
  cv::minMaxLoc(a.reshape(1), &lo, &hi);
  CHECK(lo >= 255 * 0.08 - 1);
  CHECK(hi <= 255 * 0.16 + 1);
  CHECK(hi - lo > 5);  // textured
  cv::Scalar mean = cv::mean(a);
  CHECK(mean[0] == Approx(255 * 0.12).margin(3));
  // Smooth: neighbouring pixels differ by at most a few grey levels.
  cv::Mat g;
  cv::extractChannel(a, g, 0);
  cv::Mat dx;
  cv::absdiff(g(cv::Rect(1, 0, 159, 120)), g(cv::Rect(0, 0, 159, 120)), dx);
  double dmax;
  cv::minMaxLoc(dx, nullptr, &dmax);
  CHECK(dmax <= 3);
}

TEST_CASE("MixSeed separates frames and cameras") {
  CHECK(MixSeed(1, 0, 0) != MixSeed(1, 0, 1));
  CHECK(MixSeed(1, 0, 0) != MixSeed(1, 1, 0));
  CHECK(MixSeed(1, 0, 0) != MixSeed(2, 0, 0));
  CHECK(MixSeed(1, 5, 2) == MixSeed(1, 5, 2));
}

}  // namespace
}  // namespace ellitrack::synth
