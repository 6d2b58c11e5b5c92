#include "image_files.hpp"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include <cmath>
#include <stdexcept>

namespace sandbox {

void write_png(const std::filesystem::path& file, const Rgba8Image& image) {
  if (!stbi_write_png(file.c_str(), image.width, image.height, 4, image.rgba.data(), image.width * 4))
    throw std::runtime_error("cannot write PNG " + file.string());
}

Rgba8Image read_png(const std::filesystem::path& file) {
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load(file.c_str(), &w, &h, &channels, 4);
  if (!data) throw std::runtime_error("cannot read PNG " + file.string() + ": " + stbi_failure_reason());
  Rgba8Image image{w, h, std::vector<std::uint8_t>(data, data + size_t(w) * size_t(h) * 4)};
  stbi_image_free(data);
  return image;
}

void write_exr(const std::filesystem::path& file, const ExrFrame& frame) {
  try {
    Imf::Header header(frame.width, frame.height);
    const char* names[] = {"R", "G", "B", "A"};
    for (const char* n : names) header.channels().insert(n, Imf::Channel(Imf::FLOAT));
    header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
    Imf::FrameBuffer fb;
    const size_t px = 4 * sizeof(float), row = px * size_t(frame.width);
    for (int c = 0; c < 4; ++c)
      fb.insert(names[c], Imf::Slice(Imf::FLOAT, (char*)(frame.rgba.data() + c), px, row));
    fb.insert("Z", Imf::Slice(Imf::FLOAT, (char*)frame.depth_m.data(), sizeof(float), sizeof(float) * size_t(frame.width)));
    Imf::OutputFile out(file.c_str(), header);
    out.setFrameBuffer(fb);
    out.writePixels(frame.height);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write EXR " + file.string() + ": " + e.what());
  }
}

ExrFrame read_exr(const std::filesystem::path& file) {
  try {
    Imf::InputFile in(file.c_str());
    const Imath::Box2i dw = in.header().dataWindow();
    ExrFrame f;
    f.width = dw.max.x - dw.min.x + 1;
    f.height = dw.max.y - dw.min.y + 1;
    f.rgba.assign(size_t(f.width) * size_t(f.height) * 4, NAN);
    f.depth_m.assign(size_t(f.width) * size_t(f.height), NAN);
    const char* names[] = {"R", "G", "B", "A"};
    for (const char* n : names)
      if (!in.header().channels().findChannel(n)) throw std::runtime_error(std::string("no channel ") + n);
    if (!in.header().channels().findChannel("Z")) throw std::runtime_error("no channel Z");
    const size_t px = 4 * sizeof(float), row = px * size_t(f.width);
    // Slices are addressed from the data window's origin.
    const ptrdiff_t origin = -(ptrdiff_t(dw.min.x) + ptrdiff_t(dw.min.y) * ptrdiff_t(f.width));
    Imf::FrameBuffer fb;
    for (int c = 0; c < 4; ++c)
      fb.insert(names[c], Imf::Slice(Imf::FLOAT, (char*)(f.rgba.data() + origin * 4 + c), px, row));
    fb.insert("Z", Imf::Slice(Imf::FLOAT, (char*)(f.depth_m.data() + origin), sizeof(float),
                              sizeof(float) * size_t(f.width)));
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    return f;
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot read EXR " + file.string() + ": " + e.what());
  }
}

float srgb_to_linear(std::uint8_t v) {
  const float c = float(v) / 255.0f;
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

}  // namespace sandbox
