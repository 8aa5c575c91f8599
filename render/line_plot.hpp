// Probe plots (pressure histories, crevasse and deflection curves) as PNG + CSV.
#pragma once
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

class vtkImageData;

namespace undex::render {

struct PlotSeries {
  std::string name;  // legend entry, e.g. "SPH, point 1"
  std::vector<double> x;
  std::vector<double> y;  // same length as x
  bool markers = false;   // points (circles), not a line: maps and scatter charts
  int colour = -1;        // palette index (see addSeries); -1: by the series' order
};

struct LinePlotOptions {
  std::string title;    // optional, above the chart
  std::string x_title;  // e.g. "Time"
  std::string x_unit;   // e.g. "µs"; axis title "Time [µs]"
  std::string y_title;  // e.g. "Pressure"
  std::string y_unit;   // e.g. "MPa"
  int width_px = 800;
  int height_px = 600;
  // Fixed axis ranges {min, max} (both given, min < max); otherwise VTK's automatic range, which
  // puts points at the very edge (maps: give room around the markers and for the legend).
  double x_range[2] = {NAN, NAN};
  double y_range[2] = {NAN, NAN};
};

// A vtkChartXY in a vtkContextView on the offscreen context. Values are plotted as given: pass
// them in the units named in the axis titles.
class LinePlot {
 public:
  explicit LinePlot(LinePlotOptions options);

  // Solid line, colours in order: black, red, blue, green, magenta, orange, ...
  void addSeries(PlotSeries series);
  // A dashed (black) curve, e.g. an empirical formula or a published result; replaces any
  // earlier reference curves.
  void setReference(PlotSeries reference);
  // One more dashed curve, in the colour of solid series number `colour_of_series` (black if
  // negative): an empirical curve drawn next to the series it belongs to.
  void addReference(PlotSeries reference, int colour_of_series = -1);

  vtkSmartPointer<vtkImageData> render() const;

  // Writes `png_path` and, next to it, the same stem with ".csv": a header line with the column
  // names and units, then the numbers (shortest round-trip decimal). If every curve has the same
  // x values the CSV has one x column and one y column per curve; otherwise an x and a y column
  // per curve, shorter curves leaving empty cells. Both files are written atomically.
  void write(const std::filesystem::path& png_path) const;
  std::string csvText() const;

  const std::vector<PlotSeries>& series() const { return series_; }

 private:
  LinePlotOptions options_;
  std::vector<PlotSeries> series_;
  struct Reference {
    PlotSeries series;
    int colour_of_series = -1;
  };
  std::vector<Reference> references_;
};

}  // namespace undex::render
