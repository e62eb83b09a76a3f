#include "semmap/core/carmen.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

// next_in as a pointer to const: the input buffer is never written through.
#define ZLIB_CONST
#include <zlib.h>

#include "semmap/core/io_error.hpp"
#include "semmap/core/mapped_file.hpp"
#include "semmap/core/text_fields.hpp"

namespace semmap {
namespace {

using text::is_blank;
using text::parse_finite;

constexpr double kPi = 3.14159265358979323846;

void split_words(std::string_view line, std::vector<std::string_view>& words) {
  words.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    const std::size_t begin = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    if (i > begin) words.push_back(line.substr(begin, i - begin));
  }
}

class LineParser {
 public:
  LineParser(const std::string& file, std::size_t line, std::string kind)
      : file_(file), line_(line), kind_(std::move(kind)) {}

  [[noreturn]] void fail(const std::string& reason) const { throw ParseError(file_, line_, kind_ + ": " + reason); }

  double number(std::string_view word, const std::string& what) const {
    double value = 0.0;
    if (!parse_finite(word, value)) fail(what + " is not a finite number: '" + std::string(word) + "'");
    return value;
  }

 private:
  const std::string& file_;
  std::size_t line_;
  std::string kind_;
};

LaserScan2D parse_flaser(const std::vector<std::string_view>& f, const LineParser& p) {
  if (f.size() < 2) p.fail("missing num_readings");
  std::size_t n = 0;
  {
    const char* end = f[1].data() + f[1].size();
    const auto [ptr, ec] = std::from_chars(f[1].data(), end, n);
    if (ec != std::errc() || ptr != end || n < kCarmenMinReadings || n > kCarmenMaxReadings) {
      p.fail("num_readings is not an integer in [" + std::to_string(kCarmenMinReadings) + ", " +
             std::to_string(kCarmenMaxReadings) + "]: '" + std::string(f[1]) + "'");
    }
  }
  // Checked before anything is allocated, so a huge count on a short line costs nothing.
  if (f.size() != n + 11) {
    p.fail("expected " + std::to_string(n + 11) + " fields for " + std::to_string(n) +
           " readings (FLASER n r_1..r_n x y theta odom_x odom_y odom_theta ipc_timestamp ipc_hostname "
           "logger_timestamp), got " + std::to_string(f.size()));
  }
  LaserScan2D scan;
  scan.angle_min_rad = kCarmenFlaserAngleMinRad;
  scan.angle_increment_rad = carmen_flaser_angle_increment_rad(n);
  scan.ranges_m.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string what = "range " + std::to_string(i + 1);
    const double r = p.number(f[2 + i], what);
    // Finite as a float too: 1e39 is a double but not a float.
    if (!std::isfinite(static_cast<float>(r))) p.fail(what + " is not a finite number: '" + std::string(f[2 + i]) + "'");
    if (r < 0.0) p.fail(what + " is negative: '" + std::string(f[2 + i]) + "'");
    scan.ranges_m[i] = static_cast<float>(r);
  }
  const std::size_t k = 2 + n;
  scan.laser_pose = {p.number(f[k], "x"), p.number(f[k + 1], "y"), p.number(f[k + 2], "theta")};
  scan.odom_pose = {p.number(f[k + 3], "odom_x"), p.number(f[k + 4], "odom_y"), p.number(f[k + 5], "odom_theta")};
  scan.stamp_s = p.number(f[k + 6], "ipc_timestamp");
  scan.host = std::string(f[k + 7]);
  scan.logger_stamp_s = p.number(f[k + 8], "logger_timestamp");
  return scan;
}

Odometry2D parse_odom(const std::vector<std::string_view>& f, const LineParser& p) {
  if (f.size() != 10) {
    p.fail("expected 10 fields (ODOM x y theta tv rv accel ipc_timestamp ipc_hostname logger_timestamp), got " +
           std::to_string(f.size()));
  }
  Odometry2D odom;
  odom.pose = {p.number(f[1], "x"), p.number(f[2], "y"), p.number(f[3], "theta")};
  odom.tv_mps = p.number(f[4], "tv");
  odom.rv_radps = p.number(f[5], "rv");
  odom.accel_mps2 = p.number(f[6], "accel");
  odom.stamp_s = p.number(f[7], "ipc_timestamp");
  odom.host = std::string(f[8]);
  odom.logger_stamp_s = p.number(f[9], "logger_timestamp");
  return odom;
}

// Heap bytes of one allocation of `bytes` (glibc's chunk: 8 bytes of header, 16-byte aligned, at
// least 32), so that the parsed log is charged what it really takes.
std::uint64_t heap_block_bytes(std::uint64_t bytes) {
  return bytes == 0 ? 0 : std::max<std::uint64_t>(32, (bytes + 8 + 15) / 16 * 16);
}

std::uint64_t string_heap_bytes(std::string_view s) {
  constexpr std::size_t kInlineChars = 15;  // libstdc++'s short-string buffer
  return s.size() <= kInlineChars ? 0 : heap_block_bytes(s.size() + 1);
}

// Parses a log line by line, so that a gzip stream need not be held whole. What the parsed log
// holds is bounded too: a dense FLASER line of 32 bytes parses to ~170 bytes, so a text within
// max_decompressed_bytes could still parse to several times that. Every message is charged its
// slot (with the vector's growth, old and new blocks both live while it moves), its ranges and
// its host before it is kept.
class LogBuilder {
 public:
  LogBuilder(const std::string& file, const ResourceLimits& limits) : file_(file), limits_(limits) {}

  void add_line(std::string_view line) {
    ++line_no_;
    check_line_length(line.size(), line_no_);
    split_words(line, words_);
    if (words_.empty() || words_[0].front() == '#') return;
    if (words_[0] == "FLASER" || words_[0] == "ODOM") {
      if (log_.front_scans.size() + log_.odometry.size() >= limits_.max_elements) {
        throw ParseError(file_, line_no_, "more than the limit max_elements = " + std::to_string(limits_.max_elements) +
                                              " FLASER and ODOM messages");
      }
    }
    if (words_[0] == "FLASER") {
      LaserScan2D scan = parse_flaser(words_, LineParser(file_, line_no_, "FLASER"));
      make_room(log_.front_scans, heap_block_bytes(scan.ranges_m.capacity() * sizeof(float)) + string_heap_bytes(scan.host));
      log_.front_scans.push_back(std::move(scan));
    } else if (words_[0] == "ODOM") {
      Odometry2D odom = parse_odom(words_, LineParser(file_, line_no_, "ODOM"));
      make_room(log_.odometry, string_heap_bytes(odom.host));
      log_.odometry.push_back(std::move(odom));
    } else {
      std::string kind(words_[0]);
      const auto known = log_.skipped_messages.find(kind);
      if (known != log_.skipped_messages.end()) {
        ++known->second;
      } else {
        // A map node: three pointers and a colour, then the key and the count.
        constexpr std::uint64_t kNodeBytes = 4 * sizeof(void*) + sizeof(std::pair<const std::string, std::size_t>);
        charge(heap_block_bytes(kNodeBytes) + string_heap_bytes(kind));
        log_.skipped_messages.emplace(std::move(kind), 1);
      }
    }
  }

  // Every line of `text` but a last one without its newline, which is returned.
  std::string_view add_complete_lines(std::string_view text) {
    for (std::size_t eol = text.find('\n'); eol != std::string_view::npos; eol = text.find('\n')) {
      add_line(text.substr(0, eol));
      text.remove_prefix(eol + 1);
    }
    return text;
  }

  // A line still being assembled from inflate blocks is refused as soon as it is too long, not
  // once its newline arrives (it may never).
  void check_partial_line(std::size_t bytes) const { check_line_length(bytes, line_no_ + 1); }

  CarmenLog take() { return std::move(log_); }

 private:
  void check_line_length(std::size_t bytes, std::size_t line_no) const {
    if (bytes > kCarmenMaxLineBytes) {
      throw ParseError(file_, line_no, "a line longer than " + std::to_string(kCarmenMaxLineBytes) + " bytes");
    }
  }

  void charge(std::uint64_t bytes) {
    if (bytes > limits_.max_decompressed_bytes - std::min(held_bytes_, limits_.max_decompressed_bytes)) {
      throw ParseError(file_, line_no_, "the parsed messages would take more than the limit max_decompressed_bytes = " +
                                            std::to_string(limits_.max_decompressed_bytes) + " bytes of memory");
    }
    held_bytes_ += bytes;
  }

  // Charges a message's heap, and the vector's growth when it is full, before the message is kept;
  // grows the vector itself so that the charge is what it allocates.
  template <class T>
  void make_room(std::vector<T>& messages, std::uint64_t message_heap_bytes) {
    if (messages.size() < messages.capacity()) {
      charge(message_heap_bytes);
      return;
    }
    const std::size_t old_capacity = messages.capacity();
    const std::size_t new_capacity = std::max<std::size_t>(64, 2 * old_capacity);
    const std::uint64_t old_block = old_capacity == 0 ? 0 : heap_block_bytes(old_capacity * sizeof(T));
    const std::uint64_t new_block = heap_block_bytes(new_capacity * sizeof(T));
    // held_bytes_ has the old block: charged with the new one, both live while the messages move.
    charge(message_heap_bytes + new_block);
    messages.reserve(new_capacity);
    held_bytes_ -= old_block;
  }

  const std::string& file_;
  const ResourceLimits& limits_;
  CarmenLog log_;
  std::vector<std::string_view> words_;
  std::size_t line_no_ = 0;
  std::uint64_t held_bytes_ = 0;  // what log_ holds on the heap, as charged
};

// Inflates a whole gzip file (several members are allowed, as gzip itself allows) through fixed-size
// buffers and parses it as it comes; at most limits.max_decompressed_bytes are inflated.
CarmenLog parse_gzip(std::string_view compressed, const std::string& path, const ResourceLimits& limits) {
  z_stream zs{};
  if (inflateInit2(&zs, 16 + MAX_WBITS) != Z_OK) throw ParseError(path, 0, "cannot initialise zlib");
  struct End {
    z_stream* zs;
    ~End() { inflateEnd(zs); }
  } end_at_exit{&zs};

  LogBuilder builder(path, limits);
  std::vector<char> output(1 << 18);
  std::string partial_line;  // the end of one block, continued in the next
  std::uint64_t inflated_bytes = 0;
  bool member_complete = false;
  std::size_t next_in = 0;
  for (;;) {
    if (zs.avail_in == 0) {
      const std::size_t got = std::min<std::size_t>(compressed.size() - next_in, 1u << 20);
      if (got == 0) break;
      zs.next_in = reinterpret_cast<const Bytef*>(compressed.data() + next_in);
      zs.avail_in = static_cast<uInt>(got);
      next_in += got;
    }
    if (member_complete) {  // bytes after a member: they must be another member
      inflateReset(&zs);
      member_complete = false;
    }
    zs.next_out = reinterpret_cast<Bytef*>(output.data());
    zs.avail_out = static_cast<uInt>(output.size());
    const int rc = inflate(&zs, Z_NO_FLUSH);
    const std::size_t produced = output.size() - zs.avail_out;
    inflated_bytes += produced;
    if (inflated_bytes > limits.max_decompressed_bytes) {
      throw ParseError(path, 0, "gzip data inflates to more than the limit max_decompressed_bytes = " +
                                    std::to_string(limits.max_decompressed_bytes) + " bytes");
    }
    std::string_view block(output.data(), produced);
    if (!partial_line.empty()) {
      const std::size_t eol = block.find('\n');
      partial_line.append(block.substr(0, eol));
      builder.check_partial_line(partial_line.size());
      if (eol == std::string_view::npos) {
        block = {};
      } else {
        builder.add_line(partial_line);
        partial_line.clear();
        block.remove_prefix(eol + 1);
      }
    }
    partial_line.append(builder.add_complete_lines(block));
    builder.check_partial_line(partial_line.size());
    if (rc == Z_STREAM_END) {
      member_complete = true;
    } else if (rc == Z_OK || (rc == Z_BUF_ERROR && zs.avail_in == 0)) {
      // progress made, or more input needed
    } else {
      throw ParseError(path, 0, std::string("corrupt gzip stream: ") + (zs.msg != nullptr ? zs.msg : zError(rc)));
    }
  }
  if (!member_complete) throw ParseError(path, 0, "truncated gzip stream");
  if (!partial_line.empty()) builder.add_line(partial_line);
  return builder.take();
}

void append_number(std::string& out, double value) {
  char buffer[32];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);  // shortest exact form
  out.append(buffer, ec == std::errc() ? ptr : buffer);
}

void append_number(std::string& out, float value) {
  char buffer[32];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, ec == std::errc() ? ptr : buffer);
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("write_carmen: " + what);
}

void check_host(const std::string& host) {
  bool ok = !host.empty();
  for (char c : host) ok = ok && !is_blank(c) && c != '\n' && c != '\0';
  require(ok, "host '" + host + "' is empty or not one word");
}

void append_scan(std::string& out, const LaserScan2D& scan) {
  const std::size_t n = scan.ranges_m.size();
  require(n >= kCarmenMinReadings && n <= kCarmenMaxReadings, "a scan has " + std::to_string(n) + " ranges");
  // FLASER stores no angles: a scan with others would come back with the wrong geometry.
  require(std::abs(scan.angle_min_rad - kCarmenFlaserAngleMinRad) < 1e-9 &&
              std::abs(scan.angle_increment_rad - carmen_flaser_angle_increment_rad(n)) < 1e-12,
          "a scan's angles are not those FLASER implies for " + std::to_string(n) + " readings");
  require(scan.laser_pose.allFinite() && scan.odom_pose.allFinite() && std::isfinite(scan.stamp_s) &&
              std::isfinite(scan.logger_stamp_s),
          "a scan has a non-finite pose or stamp");
  check_host(scan.host);
  out += "FLASER ";
  out += std::to_string(n);
  for (float r : scan.ranges_m) {
    require(std::isfinite(r) && r >= 0.0f, "a range is negative or not finite");
    out += ' ';
    append_number(out, r);
  }
  for (double v : {scan.laser_pose.x(), scan.laser_pose.y(), scan.laser_pose.z(), scan.odom_pose.x(),
                   scan.odom_pose.y(), scan.odom_pose.z(), scan.stamp_s}) {
    out += ' ';
    append_number(out, v);
  }
  out += ' ' + scan.host + ' ';
  append_number(out, scan.logger_stamp_s);
  out += '\n';
}

void append_odom(std::string& out, const Odometry2D& odom) {
  require(odom.pose.allFinite() && std::isfinite(odom.tv_mps) && std::isfinite(odom.rv_radps) &&
              std::isfinite(odom.accel_mps2) && std::isfinite(odom.stamp_s) && std::isfinite(odom.logger_stamp_s),
          "an odometry message has a non-finite value");
  check_host(odom.host);
  out += "ODOM";
  for (double v : {odom.pose.x(), odom.pose.y(), odom.pose.z(), odom.tv_mps, odom.rv_radps, odom.accel_mps2,
                   odom.stamp_s}) {
    out += ' ';
    append_number(out, v);
  }
  out += ' ' + odom.host + ' ';
  append_number(out, odom.logger_stamp_s);
  out += '\n';
}

}  // namespace

// CARMEN's carmen_laser_guess_angle_increment(), the step its reader assumes for FLASER.
double carmen_flaser_angle_increment_rad(std::size_t num_readings) {
  switch (num_readings) {
    case 180:
    case 181:
      return kPi / 180.0;
    case 360:
    case 361:
      return kPi / 360.0;
    case 400:
    case 401:
      return kPi / 720.0;
    default:
      return num_readings < 2 ? 0.0 : kPi / static_cast<double>(num_readings - 1);
  }
}

CarmenLog parse_carmen(const std::string& text, const std::string& file, const ResourceLimits& limits) {
  LogBuilder builder(file, limits);
  const std::string_view rest = builder.add_complete_lines(text);
  if (!rest.empty()) builder.add_line(rest);
  return builder.take();
}

CarmenLog read_carmen(const std::string& path, const ResourceLimits& limits) {
  const MappedFile file(path, limits);
  const std::string_view bytes = file.bytes();
  const bool gzip = bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
                    static_cast<unsigned char>(bytes[1]) == 0x8b;
  if (gzip) return parse_gzip(bytes, path, limits);
  LogBuilder builder(path, limits);
  const std::string_view rest = builder.add_complete_lines(bytes);
  if (!rest.empty()) builder.add_line(rest);
  return builder.take();
}

void write_carmen(const std::string& path, const CarmenLog& log) {
  std::string out = "# FLASER and ODOM (m, rad, s; written by semmap)\n";
  std::size_t o = 0, s = 0;
  while (o < log.odometry.size() || s < log.front_scans.size()) {
    const bool odom_next = s == log.front_scans.size() ||
                           (o < log.odometry.size() && log.odometry[o].stamp_s <= log.front_scans[s].stamp_s);
    if (odom_next) {
      append_odom(out, log.odometry[o++]);
    } else {
      append_scan(out, log.front_scans[s++]);
    }
  }
  std::ofstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot open for writing");
  file << out;
  if (!file) throw std::runtime_error(path + ": write failed");
}

}  // namespace semmap
