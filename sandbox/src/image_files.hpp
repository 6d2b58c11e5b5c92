#pragma once
// Image files of captured frames: PNG (8-bit sRGB, through Debian's libstb)
// and OpenEXR (linear float colour plus a Z channel of eye-space depth in
// metres). Rows are top to bottom in every buffer here.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace sandbox {

struct Rgba8Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // 4 bytes per pixel
};

// Linear colour and depth, as the EXR holds them.
struct ExrFrame {
  int width = 0, height = 0;
  std::vector<float> rgba;      // 4 floats per pixel, linear
  std::vector<float> depth_m;   // distance along the view axis, metres (the far plane where nothing was drawn)
};

// Throw std::runtime_error naming the file on failure.
void write_png(const std::filesystem::path& file, const Rgba8Image& image);
Rgba8Image read_png(const std::filesystem::path& file);
void write_exr(const std::filesystem::path& file, const ExrFrame& frame);
ExrFrame read_exr(const std::filesystem::path& file);

// sRGB-encoded byte to linear, for writing a displayed frame as an EXR.
float srgb_to_linear(std::uint8_t v);

}  // namespace sandbox
