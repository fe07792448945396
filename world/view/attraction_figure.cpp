#include "world/view/attraction_figure.hpp"

#include "maps/error.hpp"

#include <fmt/format.h>
#include <mrpt/img/CImage.h>
#include <mrpt/img/TColor.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace swarmbuild {

namespace {

using mrpt::img::TColor;

// Layout, pixels: four panels side by side, each a square plot box with room for labels.
constexpr int kPanel = 330;
constexpr int kBox = 260;
constexpr int kLeft = 50;
constexpr int kTop = 50;
constexpr int kHeight = 380;
// The paper's histograms: 1 s bins up to 35 s; later times go in one last bin.
constexpr int kBins = 35;

const TColor kWhite(255, 255, 255), kBlack(0, 0, 0), kGrey(150, 150, 150);
const TColor kBar(90, 130, 200), kFit(210, 40, 40);

const char* configurationName(int k) {
  return k == 1 ? "open floor" : k == 2 ? "beside one cube" : "corner of an L";
}

void axes(mrpt::img::CImage& img, int x0, int y0) {
  img.line(x0, y0, x0, y0 - kBox, kBlack);
  img.line(x0, y0, x0 + kBox, y0, kBlack);
}

}  // namespace

void writeAttractionFigure(const std::string& path,
                           const std::vector<tank::AttractionResult>& results, double cap) {
  const int width = kPanel * static_cast<int>(results.size() + 1) + 20;
  mrpt::img::CImage img(width, kHeight, mrpt::img::CH_RGB);
  img.filledRectangle(0, 0, width - 1, kHeight - 1, kWhite);
  img.selectTextFont("6x13");

  // One count scale for the three histograms, so that their shapes compare.
  std::vector<std::vector<int>> counts;
  double top = 1;
  for (const tank::AttractionResult& r : results) {
    std::vector<int> c(kBins + 1, 0);
    for (const tank::AttractionTrial& t : r.trials) {
      ++c[static_cast<std::size_t>(std::min<double>(std::floor(t.time), kBins))];
    }
    top = std::max(top, static_cast<double>(*std::max_element(c.begin(), c.end())));
    if (r.fit.events > 0) {
      top = std::max(top, static_cast<double>(r.fit.trials) * -std::expm1(-r.fit.rate));
    }
    counts.push_back(std::move(c));
  }
  top = std::ceil(top * 1.1);

  const double binWidth = static_cast<double>(kBox) / (kBins + 1);
  for (std::size_t p = 0; p < results.size(); ++p) {
    const tank::AttractionResult& r = results[p];
    const int x0 = kLeft + static_cast<int>(p) * kPanel, y0 = kTop + kBox;
    img.textOut(x0, 12,
                fmt::format("(c) k = {}: {}", r.configuration, configurationName(r.configuration)),
                kBlack);
    img.textOut(x0, 28,
                r.fit.events > 0 ? fmt::format("n = {}, mean {:.2f} s, KS p = {:.2f}", r.fit.trials,
                                               r.fit.mean, r.fit.ksPValue)
                                 : fmt::format("n = {}, all censored at {:g} s", r.fit.trials, cap),
                kBlack);
    for (int b = 0; b <= kBins; ++b) {
      const int h =
          static_cast<int>(std::lround(counts[p][static_cast<std::size_t>(b)] / top * kBox));
      if (h == 0) continue;
      const int xa = x0 + static_cast<int>(b * binWidth) + 1;
      const int xb = x0 + static_cast<int>((b + 1) * binWidth) - 1;
      img.filledRectangle(xa, y0 - h, xb, y0 - 1, b == kBins ? kGrey : kBar);
    }
    if (r.fit.events > 0) {
      // The fit's expected count per 1 s bin, n (exp(-lambda b) - exp(-lambda (b + 1))).
      int px = 0, py = 0;
      for (int b = 0; b < kBins; ++b) {
        const double expected = static_cast<double>(r.fit.trials) *
                                (std::exp(-r.fit.rate * b) - std::exp(-r.fit.rate * (b + 1)));
        const int x = x0 + static_cast<int>((b + 0.5) * binWidth);
        const int y = y0 - static_cast<int>(std::lround(expected / top * kBox));
        if (b > 0) img.line(px, py, x, y, kFit, 2);
        px = x;
        py = y;
      }
    }
    axes(img, x0, y0);
    for (int s = 0; s <= kBins; s += 10) {
      const int x = x0 + static_cast<int>(s * binWidth);
      img.line(x, y0, x, y0 + 4, kBlack);
      img.textOut(x - 6, y0 + 8, fmt::format("{}", s), kBlack);
    }
    img.textOut(x0 + kBox - 12, y0 + 8, ">35", kGrey);
    img.textOut(x0 + 60, y0 + 26, "time to attraction, s", kBlack);
    img.textOut(x0 - 40, y0 - kBox, fmt::format("{:g}", top), kBlack);
    img.textOut(x0 - 40, y0 - 12, "0", kBlack);
    img.textOut(x0 + kBox - 110, y0 - kBox, "bars: trials", kBar);
    img.textOut(x0 + kBox - 110, y0 - kBox + 14, "line: exp. fit", kFit);
  }

  // (d): the means with their standard errors.
  const int x0 = kLeft + static_cast<int>(results.size()) * kPanel, y0 = kTop + kBox;
  double high = 1;
  for (const tank::AttractionResult& r : results) {
    if (r.fit.events > 0) high = std::max(high, r.fit.mean + r.fit.standardError);
  }
  high = std::ceil(high * 1.2);
  img.textOut(x0, 12, "(d) mean attraction time, s", kBlack);
  img.textOut(x0, 28, "bars: MLE mean; whiskers: +- 1 SE", kBlack);
  const int slot = kBox / static_cast<int>(results.size());
  for (std::size_t p = 0; p < results.size(); ++p) {
    const tank::AttractionResult& r = results[p];
    const int xa = x0 + static_cast<int>(p) * slot + slot / 4;
    const int xb = x0 + static_cast<int>(p + 1) * slot - slot / 4;
    img.textOut((xa + xb) / 2 - 18, y0 + 8, fmt::format("k = {}", r.configuration), kBlack);
    if (r.fit.events == 0) continue;
    const auto y = [&](double v) { return y0 - static_cast<int>(std::lround(v / high * kBox)); };
    img.filledRectangle(xa, y(r.fit.mean), xb, y0 - 1, kBar);
    const int xm = (xa + xb) / 2;
    const int lo = y(std::max(0.0, r.fit.mean - r.fit.standardError));
    const int hi = y(r.fit.mean + r.fit.standardError);
    img.line(xm, lo, xm, hi, kBlack, 2);
    img.line(xm - 8, lo, xm + 8, lo, kBlack, 2);
    img.line(xm - 8, hi, xm + 8, hi, kBlack, 2);
    img.textOut(xa, hi - 16, fmt::format("{:.2f}", r.fit.mean), kBlack);
  }
  axes(img, x0, y0);
  img.textOut(x0 - 40, y0 - kBox, fmt::format("{:g}", high), kBlack);
  img.textOut(x0 - 40, y0 - 12, "0", kBlack);

  if (!img.saveToFile(path)) throw Error(fmt::format("{}: cannot write the PNG", path));
}

}  // namespace swarmbuild
