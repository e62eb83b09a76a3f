// The places component. In: semmap/scans (every scan_every-th scan of the component's robot). Each
// kept scan's descriptor (NDT histogram, and openness by default) is computed on arrival, on the reader's thread (about 3 ms, two NDT
// grids; cheap next to the 100 ms between scans, so not queued); at most every period_s, when new
// scans came, all of them are categorised again (hierarchical k-means++ at delta). Out:
// semmap/places (PlaceCategories, map-like), published after every run (each lists every scan); on
// stop, out_dir/places.json and dendrogram.png when out_dir is given and a scan came.
#include "places_node.hpp"

#include <semmap/msg/PlaceCategoriesPubSubTypes.h>
#include <semmap/msg/PointCloudPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>

#include "semmap/core/format.hpp"
#include "semmap/places/place_descriptor.hpp"
#include "semmap/places/place_hierarchy.hpp"
#include "semmap/places/places_output.hpp"
#include "semmap/runtime/convert.hpp"
#include "semmap/runtime/reader.hpp"
#include "semmap/runtime/topics.hpp"
#include "semmap/runtime/worker.hpp"
#include "semmap/runtime/writer.hpp"

namespace semmap::places {
namespace {

struct ScanDescriptor {
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  Eigen::VectorXd bins;
};

constexpr double kMaxPeriodS = 86400.0;

std::optional<OptionError> require_finite(const std::string& field, double value) {
  if (std::isfinite(value)) return std::nullopt;
  return OptionError{field, "must be a finite number (got " + format_number(value) + ")"};
}

class PlacesNode : public runtime::Component {
 public:
  void configure(const config::Node& params) override {
    const std::string kind = params.optional("descriptor", descriptor_kind_name(options_.kind));
    if (const auto parsed = parse_descriptor_kind(kind)) {
      options_.kind = *parsed;
    } else {
      params.check(OptionError{"descriptor", "must be ndt_histogram (the seed's) or ndt_histogram+openness (got \"" +
                                                 kind + "\")"});
    }
    options_.openness_weight = params.optional("openness_weight", options_.openness_weight);
    options_.ndt.cell_m = params.optional("cell_m", options_.ndt.cell_m);
    options_.ndt.min_points_per_cell = params.optional("min_points_per_cell", options_.ndt.min_points_per_cell);
    params.check(options_.Validate());
    delta_ = params.optional("delta", default_delta(options_.kind));
    params.check(require_positive("delta", delta_));
    params.check(require_finite("delta", delta_));
    period_s_ = params.optional("period_s", period_s_);
    // Capped at a day: far above any useful period, and far below where turning the seconds into
    // clock ticks overflows (about 9.2e9 s in nanoseconds).
    params.check(require_in_range("period_s", period_s_, 0.0, kMaxPeriodS));
    scan_every_ = params.optional("scan_every", scan_every_);
    params.check(require_positive("scan_every", scan_every_));
    if (params.has("out_dir")) out_dir_ = params.resolve_path(params.required<std::string>("out_dir"));
  }

  void start(runtime::ComponentContext& context) override {
    context_ = &context;
    auto failed = [this](const std::string& why) { report_failure(why); };
    writer_ = std::make_unique<runtime::Writer<msg::PlaceCategoriesPubSubType>>(context.participant, runtime::topics::kPlaces);
    scans_reader_ = std::make_unique<runtime::Reader<msg::PointCloudPubSubType>>(
        context, runtime::topics::kScans,
        [this](const msg::PointCloud& m) {
          counters_.samples_in++;
          if (failed_) return;  // the worker has ended: keep nothing it would never categorise
          if (received_++ % static_cast<std::uint64_t>(scan_every_) != 0) return;
          const PointCloud cloud = runtime::from_msg(m);
          ScanDescriptor d{cloud.seq, cloud.stamp_ns, place_descriptor(cloud, options_).values};
          {
            std::lock_guard<std::mutex> lock(mutex_);
            descriptors_.push_back(std::move(d));
            dirty_ = true;
          }
          changed_.notify_one();
        },
        context.robot_id, failed);
    context.logger.info(descriptor_kind_name(options_.kind) + ", delta " + format_number(delta_) + ", " +
                        format_number(options_.ndt.cell_m) + " m cells, every " +
                        std::to_string(scan_every_) + ". scan, at most every " + format_number(period_s_) + " s" +
                        (out_dir_.empty() ? "" : ", writing to " + out_dir_));
    worker_.start([this] { run(); });
  }

  void stop() override {
    scans_reader_.reset();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;  // the worker categorises what is still waiting, publishes, writes, then ends
    }
    changed_.notify_all();
    worker_.stop();
    writer_.reset();
  }

  std::string progress() const override {
    return std::to_string(scans_) + " scans, " + std::to_string(categories_) + " categories, v" + std::to_string(version_);
  }

 private:
  void run() {
    try {
      auto next_run = std::chrono::steady_clock::now();
      while (std::optional<std::vector<ScanDescriptor>> scans = next_scans(next_run)) {
        categorise(*scans);
        next_run = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                          std::chrono::duration<double>(period_s_));
      }
      if (!out_dir_.empty() && last_) {
        std::filesystem::create_directories(out_dir_);
        std::vector<ScanStamp> stamps;
        for (const ScanDescriptor& d : last_scans_) stamps.push_back({d.seq, d.stamp_ns});
        const std::string json_path = out_dir_ + "/places.json";
        std::ofstream out(json_path);
        out << places_json(*last_, stamps, options_) << "\n";
        out.close();
        if (!out) throw std::runtime_error(json_path + ": cannot write");
        write_dendrogram_png(out_dir_ + "/dendrogram.png", *last_);
        context_->logger.info("wrote places.json and dendrogram.png to " + out_dir_);
      } else if (!out_dir_.empty()) {
        context_->logger.info("no scan came: nothing written to " + out_dir_);
      }
    } catch (const std::exception& e) {
      failed_ = true;
      report_failure(std::string("places: ") + e.what());
    }
  }

  // A copy of the descriptors once new ones came and `not_before` has passed (at once when
  // stopping); nullopt when stopping and nothing new is waiting.
  std::optional<std::vector<ScanDescriptor>> next_scans(std::chrono::steady_clock::time_point not_before) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return stopping_ || dirty_; });
    changed_.wait_until(lock, not_before, [this] { return stopping_; });
    if (!dirty_) return std::nullopt;
    dirty_ = false;
    return descriptors_;
  }

  void categorise(const std::vector<ScanDescriptor>& scans) {
    std::vector<Eigen::VectorXd> bins;
    bins.reserve(scans.size());
    for (const ScanDescriptor& d : scans) bins.push_back(d.bins);
    PlaceCategories result = categorise_places(bins, delta_);
    msg::PlaceCategories m;
    m.robot_id(context_->robot_id);
    m.header().stamp_ns(scans.back().stamp_ns);
    m.header().frame_id("map");
    m.delta(delta_);
    m.category_count(static_cast<std::uint32_t>(result.category_count()));
    for (int leaf : result.leaf_of_category) {
      m.category_sizes().push_back(static_cast<std::uint32_t>(result.nodes[static_cast<std::size_t>(leaf)].scans.size()));
    }
    m.scans().resize(scans.size());
    for (std::size_t i = 0; i < scans.size(); ++i) {
      msg::PlaceScan& s = m.scans()[i];
      s.seq(scans[i].seq);
      s.stamp_ns(scans[i].stamp_ns);
      s.category(result.category_of_scan[i]);
      for (int step : result.path_of_scan[i]) s.path().push_back(static_cast<std::uint8_t>(step));
    }
    scans_ = scans.size();
    categories_ = static_cast<std::uint64_t>(result.category_count());
    // A new scan always changes the message (it lists every scan): publish at each run.
    m.version(++version_);
    writer_->write(m);
    counters_.samples_out++;
    context_->logger.info(std::to_string(scans.size()) + " scans, " + std::to_string(result.category_count()) +
                          " categories");
    last_ = std::move(result);
    last_scans_ = scans;
  }

  PlaceDescriptorOptions options_;
  double delta_ = 0.1;
  double period_s_ = 10.0;
  int scan_every_ = 5;
  std::string out_dir_;
  runtime::ComponentContext* context_ = nullptr;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<ScanDescriptor> descriptors_;
  bool dirty_ = false;
  bool stopping_ = false;
  std::uint64_t received_ = 0;  // the reader's thread only
  std::atomic<bool> failed_{false};
  std::optional<PlaceCategories> last_;
  std::vector<ScanDescriptor> last_scans_;
  std::unique_ptr<runtime::Reader<msg::PointCloudPubSubType>> scans_reader_;
  std::unique_ptr<runtime::Writer<msg::PlaceCategoriesPubSubType>> writer_;
  runtime::Worker worker_;
  std::atomic<std::uint64_t> scans_{0};
  std::atomic<std::uint64_t> categories_{0};
  std::atomic<std::uint64_t> version_{0};
};

}  // namespace

void register_places_component(runtime::ComponentRegistry& registry) {
  registry.add("places", "unsupervised place categories of the scans (NDT histograms, hierarchical k-means++)",
               [] { return std::make_unique<PlacesNode>(); });
}

}  // namespace semmap::places
