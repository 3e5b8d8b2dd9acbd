#include "io/plot_files.h"

#include "io/png_plot.h"

namespace furrow::io {

PlotFiles write_plot(const SvgPlot& plot, const std::filesystem::path& stem) {
  std::filesystem::path base = stem;
  if (base.extension() == ".svg" || base.extension() == ".png") base.replace_extension();
  PlotFiles files{base, base};
  files.svg += ".svg";
  files.png += ".png";
  write_svg_plot(plot, files.svg);
  write_png_plot(plot, files.png);
  return files;
}

}  // namespace furrow::io
