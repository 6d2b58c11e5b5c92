#include "error_maps.hpp"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <cstdio>
#include <memory>
#include <stdexcept>

#include "output_files.hpp"

namespace pdtrack::cli {

std::string run_file_stem(const Clip& clip, const Run& run) {
  char scale[32];
  std::snprintf(scale, sizeof scale, "%.3g", run.scale);
  return std::filesystem::path(clip.name).stem().string() + "_" + std::string(to_string(run.method)) + "_scale" + scale;
}

void write_error_csv(const std::filesystem::path& file, const Model& model, const Run& run, double step_s, bool force) {
  check_writable(file, force);
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(file.string().c_str(), "w"), &std::fclose);
  if (!f) throw std::runtime_error(file.string() + ": cannot open for writing");
  std::fprintf(f.get(), "step,time_s,body,angular_deg,linear_cm\n");
  const auto bodies = static_cast<size_t>(model.body_count());
  for (int s = 0; s < run.steps; ++s)
    for (size_t i = 0; i < bodies; ++i) {
      const size_t k = static_cast<size_t>(s) * bodies + i;
      // %.9g: the float values exactly, as the EXR holds them.
      std::fprintf(f.get(), "%d,%.4f,%s,%.9g,%.9g\n", s + 1, (s + 1) * step_s, model.body(static_cast<int>(i)).name.c_str(),
                   static_cast<double>(run.angular_deg[k]), static_cast<double>(run.linear_cm[k]));
    }
  if (std::ferror(f.get())) throw std::runtime_error(file.string() + ": write failed");
}

void write_error_exr(const std::filesystem::path& file, const Model& model, const Run& run, bool force) {
  check_writable(file, force);
  const int width = run.steps, height = model.body_count();
  if (width <= 0) throw std::runtime_error(file.string() + ": the run has no steps");
  Imf::Header header(width, height);
  header.channels().insert("angular_deg", Imf::Channel(Imf::FLOAT));
  header.channels().insert("linear_cm", Imf::Channel(Imf::FLOAT));
  std::string names;
  for (int i = 0; i < height; ++i) names += (i ? "," : "") + model.body(i).name;
  header.insert("pdtrack_rows", Imf::StringAttribute(names));
  header.insert("pdtrack_columns", Imf::StringAttribute("simulation steps 1.." + std::to_string(width)));
  header.insert("pdtrack_method", Imf::StringAttribute(std::string(to_string(run.method))));
  // The arrays are step-major: pixel (x = step, y = body) at step * height + body.
  const size_t x_stride = sizeof(float) * static_cast<size_t>(height), y_stride = sizeof(float);
  Imf::FrameBuffer fb;
  fb.insert("angular_deg", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(run.angular_deg.data())),
                                      x_stride, y_stride));
  fb.insert("linear_cm", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(run.linear_cm.data())),
                                    x_stride, y_stride));
  Imf::OutputFile out(file.string().c_str(), header);
  out.setFrameBuffer(fb);
  out.writePixels(height);
}

}  // namespace pdtrack::cli
