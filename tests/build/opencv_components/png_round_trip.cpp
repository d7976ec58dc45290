// A 16-bit 3 x 5 ramp, blurred (imgproc), encoded as PNG and decoded (imgcodecs): exits 0 only if
// every pixel comes back.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <vector>

int main() {
  cv::Mat ramp(3, 5, CV_16UC1);
  for (int r = 0; r < ramp.rows; ++r) {
    for (int c = 0; c < ramp.cols; ++c) ramp.at<unsigned short>(r, c) = static_cast<unsigned short>(1000 * r + 7 * c);
  }
  cv::Mat blurred;
  cv::GaussianBlur(ramp, blurred, cv::Size(3, 3), 0.0);
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", blurred, png)) return 1;
  const cv::Mat back = cv::imdecode(png, cv::IMREAD_UNCHANGED);
  if (back.type() != CV_16UC1 || back.size() != blurred.size()) return 2;
  const bool same = cv::countNonZero(back != blurred) == 0;
  std::printf("%zu-byte PNG, %s\n", png.size(), same ? "identical" : "DIFFERENT");
  return same ? 0 : 3;
}
