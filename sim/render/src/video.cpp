#include "trajsim/render/video.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "trajsim/io/subprocess.hpp"
#include "trajsim/io/atomic_path.hpp"

namespace trajsim::sim {

Image::Image(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) : width(w), height(h) {
  if (w < 0 || h < 0) throw std::invalid_argument("Image: negative size");
  rgb.resize(3 * static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = r;
    rgb[i + 1] = g;
    rgb[i + 2] = b;
  }
}

void Image::paste(const Image& src, int x, int y) {
  const int x0 = std::max(0, x), x1 = std::min(width, x + src.width);
  if (x1 <= x0) return;
  for (int row = std::max(0, y); row < std::min(height, y + src.height); ++row) {
    std::copy_n(src.pixel(x0 - x, row - y), 3 * (x1 - x0), pixel(x0, row));
  }
}

// ---------------------------------------------------------------------------
// PNG: signature, IHDR, one IDAT (zlib), IEND; each row filtered by whichever
// of None, Sub, Up gives the smallest sum of absolute (signed) bytes

namespace {

void put_u32(std::string& out, std::uint32_t v) {
  out += static_cast<char>(v >> 24);
  out += static_cast<char>(v >> 16);
  out += static_cast<char>(v >> 8);
  out += static_cast<char>(v);
}

void put_chunk(std::string& out, const char type[4], const std::string& data) {
  put_u32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = out.size();
  out.append(type, 4);
  out += data;
  const auto* bytes = reinterpret_cast<const Bytef*>(out.data() + start);
  put_u32(out, static_cast<std::uint32_t>(crc32(0L, bytes, static_cast<uInt>(out.size() - start))));
}

// the filtered scanlines (filter byte + row) of the image
std::string filtered_rows(const Image& im) {
  const std::size_t stride = 3 * static_cast<std::size_t>(im.width);
  std::string out;
  out.reserve((stride + 1) * im.height);
  std::string candidate[3];
  for (auto& c : candidate) c.resize(stride);
  for (int y = 0; y < im.height; ++y) {
    const std::uint8_t* row = im.pixel(0, y);
    const std::uint8_t* up = y > 0 ? im.pixel(0, y - 1) : nullptr;
    long cost[3] = {0, 0, 0};
    for (std::size_t i = 0; i < stride; ++i) {
      const std::uint8_t v[3] = {row[i], static_cast<std::uint8_t>(row[i] - (i >= 3 ? row[i - 3] : 0)),
                                 static_cast<std::uint8_t>(row[i] - (up ? up[i] : 0))};
      for (int f = 0; f < 3; ++f) {
        candidate[f][i] = static_cast<char>(v[f]);
        cost[f] += std::abs(static_cast<int>(static_cast<std::int8_t>(v[f])));
      }
    }
    const int best = static_cast<int>(std::min_element(cost, cost + 3) - cost);
    out += static_cast<char>(best == 0 ? 0 : best == 1 ? 1 : 2);  // None 0, Sub 1, Up 2
    out += candidate[best];
  }
  return out;
}

}  // namespace

std::string encode_png(const Image& image, int level) {
  if (image.width <= 0 || image.height <= 0) throw std::invalid_argument("encode_png: empty image");
  if (image.rgb.size() != 3 * static_cast<std::size_t>(image.width) * image.height) {
    throw std::invalid_argument("encode_png: rgb holds the wrong number of bytes");
  }
  std::string out("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  put_u32(ihdr, static_cast<std::uint32_t>(image.width));
  put_u32(ihdr, static_cast<std::uint32_t>(image.height));
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bits, RGB, deflate, adaptive filters, no interlace
  put_chunk(out, "IHDR", ihdr);

  const std::string raw = filtered_rows(image);
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string z(size, '\0');
  const int rc = compress2(reinterpret_cast<Bytef*>(z.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
                           static_cast<uLong>(raw.size()), std::clamp(level, 0, 9));
  if (rc != Z_OK) throw std::runtime_error("encode_png: zlib compress2 failed");  // only out of memory
  z.resize(size);
  put_chunk(out, "IDAT", z);
  put_chunk(out, "IEND", "");
  return out;
}

std::optional<Error> write_png(const std::string& path, const Image& image, int level) {
  return write_file_atomic(path, encode_png(image, level));
}

// ---------------------------------------------------------------------------
// VideoWriter

struct VideoWriter::State {
  AtomicPath file;
  int width = 0, height = 0;
  std::unique_ptr<detail::Subprocess> ffmpeg;
  long frames = 0;
  std::optional<Error> error;
  bool finished = false;

  explicit State(const std::string& path) : file(path) {}
};

VideoWriter::VideoWriter(std::unique_ptr<State> state) : state_(std::move(state)) {}
VideoWriter::~VideoWriter() = default;  // kills ffmpeg (Subprocess), removes the temporary (AtomicPath)

Result<std::unique_ptr<VideoWriter>> VideoWriter::create(const std::string& path, int width, int height,
                                                         const VideoOptions& options) {
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0) {
    return Error{path + ": video size " + std::to_string(width) + "x" + std::to_string(height) +
                 ": width and height must be positive and even (H.264 yuv420p)"};
  }
  if (!(options.fps > 0) || !std::isfinite(options.fps)) {
    return Error{path + ": " + invalid("fps", options.fps, "must be > 0").message};
  }
  if (options.crf < 0 || options.crf > 51) {
    return Error{path + ": " + invalid("crf", options.crf, "must be in 0..51").message};
  }
  auto state = std::make_unique<State>(path);
  state->width = width;
  state->height = height;
  char size[32], fps[32];
  std::snprintf(size, sizeof size, "%dx%d", width, height);
  std::snprintf(fps, sizeof fps, "%.10g", options.fps);
  auto ffmpeg = detail::Subprocess::start({"ffmpeg",
                                           "-hide_banner",
                                           "-loglevel",
                                           "error",
                                           "-y",
                                           "-f",
                                           "rawvideo",
                                           "-pix_fmt",
                                           "rgb24",
                                           "-s",
                                           size,
                                           "-r",
                                           fps,
                                           "-i",
                                           "-",
                                           "-c:v",
                                           "libx264",
                                           "-threads",
                                           "1",
                                           "-preset",
                                           options.preset,
                                           "-crf",
                                           std::to_string(options.crf),
                                           "-pix_fmt",
                                           "yuv420p",
                                           "-movflags",
                                           "+faststart",
                                           "-f",
                                           "mp4",
                                           state->file.temp_path()});
  if (!ffmpeg) return Error{path + ": " + ffmpeg.error().message};
  state->ffmpeg = std::move(ffmpeg).value();
  return std::unique_ptr<VideoWriter>(new VideoWriter(std::move(state)));
}

std::optional<Error> VideoWriter::add(const Image& frame) {
  auto& s = *state_;
  if (s.finished) throw std::logic_error("VideoWriter::add after finish() for " + s.file.final_path());
  if (frame.width != s.width || frame.height != s.height) {
    throw std::invalid_argument("VideoWriter::add: frame " + std::to_string(frame.width) + "x" +
                                std::to_string(frame.height) + ", video " + std::to_string(s.width) + "x" +
                                std::to_string(s.height));
  }
  if (s.error) return s.error;
  if (auto e = s.ffmpeg->write(frame.rgb.data(), frame.rgb.size())) {
    // the reason is ffmpeg's exit message
    auto why = s.ffmpeg->finish();
    s.error = Error{s.file.final_path() + ": " + (why ? why->message : e->message)};
    return s.error;
  }
  ++s.frames;
  return std::nullopt;
}

std::optional<Error> VideoWriter::finish() {
  auto& s = *state_;
  if (s.finished) throw std::logic_error("VideoWriter::finish called twice for " + s.file.final_path());
  s.finished = true;
  if (s.error) return s.error;
  if (s.frames == 0) return Error{s.file.final_path() + ": no frames"};
  if (auto e = s.ffmpeg->finish()) return Error{s.file.final_path() + ": " + e->message};
  return s.file.commit();
}

long VideoWriter::frames() const { return state_->frames; }
const std::string& VideoWriter::final_path() const { return state_->file.final_path(); }

}  // namespace trajsim::sim
