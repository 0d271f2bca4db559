// Images and video: an RGB image, PNG files (a small zlib encoder), and
// video.mp4 through the ffmpeg program (H.264, frames streamed through a pipe:
// memory does not grow with the number of frames). Every file is written under
// a temporary name and renamed when complete (atomic_path.hpp).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "trajsim/planners/result.hpp"

namespace trajsim::sim {

/// An 8-bit RGB image, rows top to bottom, no padding: pixel (x, y) is at
/// rgb[3 * (y * width + x)].
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;

  Image() = default;
  /// A width × height image filled with one colour.
  Image(int w, int h, std::uint8_t r = 0, std::uint8_t g = 0, std::uint8_t b = 0);

  std::uint8_t* pixel(int x, int y) { return &rgb[3 * (static_cast<std::size_t>(y) * width + x)]; }
  const std::uint8_t* pixel(int x, int y) const { return &rgb[3 * (static_cast<std::size_t>(y) * width + x)]; }

  /// Copies `src` with its top-left corner at (x, y); parts outside are clipped.
  void paste(const Image& src, int x, int y);

  bool operator==(const Image&) const = default;
};

/// The bytes of a PNG file of `image` (8-bit RGB, no interlace; zlib `level` 0..9).
std::string encode_png(const Image& image, int level = 6);

/// Writes `image` as a PNG file, atomically. Errors name `path`.
[[nodiscard]] std::optional<Error> write_png(const std::string& path, const Image& image, int level = 6);

/// How video.mp4 is encoded (libx264; see `man ffmpeg-codecs`).
struct VideoOptions {
  double fps = 30;  //!< frame rate [1/s], > 0
  int crf = 20;     //!< constant rate factor 0..51, lower is better quality
  std::string preset =
      "veryfast";  //!< x264 preset: ultrafast ... veryslow (veryfast: ~same size here, less CPU taken from rendering)
};

/// Streams frames into an H.264 MP4 through the ffmpeg program:
///   ffmpeg -f rawvideo -pix_fmt rgb24 -s WxH -r FPS -i - -c:v libx264 -threads 1
///          -preset P -crf C -pix_fmt yuv420p -movflags +faststart -f mp4 TEMP
/// One encoder thread: the frames are drawn by one process per CPU already (frame_workers.hpp),
/// and x264's own threads cost 1.50 s of CPU for the Omega's 120 frames against 1.07 s in one
/// thread (the same bytes), which encodes 110 frames/s, four times what the workers draw.
/// The file appears under its final name only after finish() succeeds.
class VideoWriter {
 public:
  /// Starts ffmpeg writing `path` (a temporary name beside it until finish()).
  /// width and height must be even (yuv420p) and positive. Errors name `path`,
  /// or say that ffmpeg is not installed.
  static Result<std::unique_ptr<VideoWriter>> create(const std::string& path, int width, int height,
                                                     const VideoOptions& options = {});

  /// Stops ffmpeg and removes the temporary file unless finish() succeeded.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Sends one frame (width × height as created; a different size is a
  /// programmer error, std::invalid_argument). A failure (ffmpeg gone) is kept
  /// and returned, and by finish(); later frames are dropped.
  std::optional<Error> add(const Image& frame);

  /// Waits for ffmpeg to write the file and renames it onto the final path.
  /// Call once.
  [[nodiscard]] std::optional<Error> finish();

  /// Frames sent so far.
  long frames() const;
  const std::string& final_path() const;

 private:
  struct State;
  explicit VideoWriter(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace trajsim::sim
