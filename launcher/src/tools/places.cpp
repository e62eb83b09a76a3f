// semmap places: unsupervised place categorisation of single scans (docs/methods/places.md): NDT
// histograms, hierarchical k-means++ cut at the sensitivity delta; writes places.json,
// dendrogram.png and, with --poses, positions.png (docs/formats.md, "Places"). With --labels (the
// simulator's robotK/places.csv) it also prints the adjusted Rand index against each label column.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>

#include "cloud_input.hpp"
#include "semmap/core/bounded_file.hpp"
#include "semmap/core/file_listing.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/core/map_server.hpp"
#include "semmap/core/text_fields.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/places/place_descriptor.hpp"
#include "semmap/places/place_hierarchy.hpp"
#include "semmap/places/place_labels.hpp"
#include "semmap/places/places_output.hpp"
#include "semmap/places/rand_index.hpp"
#include "tool_outputs.hpp"
#include "tool.hpp"

namespace semmap::tools {
namespace {

namespace fs = std::filesystem;

struct PlacesArgs {
  std::vector<std::string> scans;
  std::string scans_dir, out_dir, poses_tum, labels_csv, map_yaml;
  double delta = 0.0;
  int every = 1;
  places::PlaceDescriptorOptions options;
  std::string descriptor = places::descriptor_kind_name(places::PlaceDescriptorOptions{}.kind);
};

// The scan's sequence number: its file name's stem when that is a whole number (the simulator's and
// the recorder's NNNNNN.pcd), else none: --poses and --labels then cannot place it.
std::optional<std::uint64_t> scan_seq(const std::string& file) {
  std::uint64_t seq = 0;
  if (text::parse_unsigned(fs::path(file).stem().string(), seq)) return seq;
  return std::nullopt;
}

void evaluate(const places::PlaceCategories& at_delta, const std::vector<Eigen::VectorXd>& descriptors,
              const std::vector<std::string>& files, const std::vector<std::uint64_t>& seqs,
              const std::string& labels_csv) {
  const places::PlaceLabels labels = places::read_place_labels(labels_csv, cli_limits());
  std::vector<std::size_t> labelled;  // scans with a label row
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (labels.by_seq.count(seqs[i])) labelled.push_back(i);
  }
  std::printf("labels %s: %zu of %zu scans labelled\n", labels_csv.c_str(), labelled.size(), files.size());
  if (labelled.empty()) return;
  std::vector<Eigen::VectorXd> d;
  for (std::size_t i : labelled) d.push_back(descriptors[i]);
  const places::PlaceCategories tree = places::categorise_places(d, 1e-9);  // the whole tree, cut below
  std::vector<int> at_delta_labelled;
  for (std::size_t i : labelled) at_delta_labelled.push_back(at_delta.category_of_scan[i]);
  std::map<std::string, std::vector<int>> truth;
  for (const std::string& column : labels.columns) {
    std::vector<std::string> names;
    for (std::size_t i : labelled) names.push_back(labels.by_seq.at(seqs[i]).at(column));
    truth[column] = places::label_ids(names);
  }
  for (const std::string& column : labels.columns) {
    const std::vector<int>& t = truth[column];
    std::printf("%s: %d labels;", column.c_str(), static_cast<int>(std::set<int>(t.begin(), t.end()).size()));
    std::printf(" ARI at delta %.6g (%d categories): %.3f;", at_delta.delta, at_delta.category_count(),
                places::adjusted_rand_index(at_delta_labelled, t));
    if (const auto a = places::agreement_at_label_count(tree, t)) {
      std::printf(" at delta %.6g (%d categories): %.3f\n", a->delta, a->categories, a->ari);
    } else {
      std::printf(" no delta gives that many categories\n");
    }
  }
  std::printf("delta      categories");
  for (const std::string& column : labels.columns) std::printf("  ARI(%s)", column.c_str());
  std::printf("\n");
  for (int k = 1; k <= 8; ++k) {
    const double delta_k = places::delta_for_category_count(tree, k);
    if (delta_k <= 0) continue;
    const places::PlaceCategories cut = places::cut_places(tree, delta_k);
    std::printf("%-10.6g %10d", delta_k, cut.category_count());
    for (const std::string& column : labels.columns) {
      std::printf("  %*.3f", static_cast<int>(column.size()) + 5, places::adjusted_rand_index(cut.category_of_scan, truth[column]));
    }
    std::printf("\n");
  }
}

int run_places(PlacesArgs args) {
  if (!(args.delta > 0.0) || !std::isfinite(args.delta)) {
    std::cerr << "semmap places: --delta: must be a finite number > 0 (got " << args.delta
              << "); smaller gives more categories\n";
    return 2;
  }
  if (args.every < 1) {
    std::cerr << "semmap places: --every: must be >= 1 (got " << args.every << ")\n";
    return 2;
  }
  if (const auto kind = places::parse_descriptor_kind(args.descriptor)) {
    args.options.kind = *kind;
  } else {
    std::cerr << "semmap places: --descriptor: \"" << args.descriptor
              << "\" is not a descriptor: ndt_histogram (the seed's) or ndt_histogram+openness\n";
    return 2;
  }
  if (auto e = args.options.Validate()) {
    const std::map<std::string, std::string> flag_of = {
        {"cell_m", "--cell"}, {"perpendicular_tie_ratio", "--tie-ratio"}, {"openness_weight", "--openness-weight"}};
    const auto flag = flag_of.find(e->field);
    std::cerr << "semmap places: " << (flag != flag_of.end() ? flag->second : e->field) << ": " << e->rule << "\n";
    return 2;
  }
  std::vector<std::string> files = args.scans;
  if (!args.map_yaml.empty() && args.poses_tum.empty()) {
    std::cerr << "semmap places: --map: draws under positions.png, which needs --poses\n";
    return 2;
  }
  if (!args.scans_dir.empty()) {
    if (!fs::is_directory(args.scans_dir)) {
      std::cerr << "semmap places: --scans: " << args.scans_dir << " is not a folder\n";
      return 2;
    }
    const std::vector<std::string> found = files_with_extensions(args.scans_dir, {".pcd", ".ply"});
    files.insert(files.end(), found.begin(), found.end());
  }
  if (files.empty()) {
    std::cerr << "semmap places: no scans: give SCAN files or --scans DIR with .pcd/.ply files\n";
    return 2;
  }
  {
    std::vector<NamedPath> inputs = {{"--scans", args.scans_dir}, {"--poses", args.poses_tum}, {"--map", args.map_yaml},
                                     {"--labels", args.labels_csv}};
    for (const std::string& f : args.scans) inputs.push_back({"SCAN", f});
    check_outputs(inputs, {{"--out", args.out_dir, true}});
  }
  std::vector<std::string> kept;
  for (std::size_t i = 0; i < files.size(); i += static_cast<std::size_t>(args.every)) kept.push_back(files[i]);
  files = std::move(kept);
  // Scan NNNNNN takes pose line NNNNNN and label row seq NNNNNN: names must be numbers for those.
  std::vector<std::uint64_t> seqs;
  if (!args.poses_tum.empty() || !args.labels_csv.empty()) {
    for (const std::string& f : files) {
      const std::optional<std::uint64_t> seq = scan_seq(f);
      if (!seq) {
        std::cerr << "semmap places: " << f << ": " << (args.poses_tum.empty() ? "--labels" : "--poses")
                  << " needs scans named by their sequence number (NNNNNN.pcd, as the simulator and the recorder "
                     "write them)\n";
        return 2;
      }
      seqs.push_back(*seq);
    }
  }

  std::vector<Eigen::VectorXd> descriptors;
  descriptors.reserve(files.size());
  double descriptor_s = 0.0;
  std::size_t without_cells = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    PointCloud scan;
    if (!read_cloud(files[i], scan)) {
      std::cerr << "semmap places: " << files[i] << ": not a .pcd or .ply file\n";
      return 2;
    }
    const auto start = std::chrono::steady_clock::now();
    const places::PlaceDescriptor h = places::place_descriptor(scan, args.options);
    descriptor_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (h.ndt.cells == 0) {
      ++without_cells;
      std::cerr << "semmap places: note: " << files[i] << ": " << scan.size()
                << " points give no NDT cell (empty or too sparse): its NDT histogram is all zeros\n";
    }
    descriptors.push_back(h.values);
    if (files.size() >= 50 && (i + 1) % (files.size() / 10) == 0) {
      std::cerr << "semmap places: descriptors " << (100 * (i + 1)) / files.size() << "% (" << i + 1 << " of "
                << files.size() << ")\n";
    }
  }
  const auto cluster_start = std::chrono::steady_clock::now();
  const places::PlaceCategories categories = places::categorise_places(descriptors, args.delta);
  const double cluster_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - cluster_start).count();

  OutputStage stage(args.out_dir);  // every file appears at the end, or none
  std::vector<std::string> names;
  for (const std::string& f : files) names.push_back(fs::path(f).filename().string());
  {
    std::ofstream out(stage.path("places.json"));
    out << places::places_json(categories, names, args.options) << "\n";
    if (!out.flush()) throw std::runtime_error(args.out_dir + "/places.json: cannot write");
  }
  places::write_dendrogram_png(stage.path("dendrogram.png"), categories);
  std::string wrote = "places.json, dendrogram.png";
  if (!args.poses_tum.empty()) {
    const Trajectory poses = read_tum(args.poses_tum);
    std::vector<std::optional<Eigen::Vector2d>> positions(files.size());
    std::size_t placed = 0;
    for (std::size_t i = 0; i < files.size(); ++i) {
      const std::uint64_t seq = seqs[i];
      if (seq < poses.size()) {
        positions[i] = poses[seq].T_frame_body.translation().head<2>();
        ++placed;
      }
    }
    if (placed < files.size()) {
      std::cerr << "semmap places: note: " << files.size() - placed << " scans have no pose in " << args.poses_tum
                << " (scan NNNNNN takes the pose on line NNNNNN)\n";
    }
    std::optional<OccupancyGrid> map;
    if (!args.map_yaml.empty()) map = read_map_server_yaml(args.map_yaml);
    places::write_positions_png(stage.path("positions.png"), categories, positions, 1200, map ? &*map : nullptr);
    wrote += ", positions.png";
  }
  stage.commit();
  std::printf("%zu scans, %d categories at delta %.6g (sizes", files.size(), categories.category_count(), args.delta);
  for (int leaf : categories.leaf_of_category) std::printf(" %zu", categories.nodes[static_cast<std::size_t>(leaf)].scans.size());
  std::printf(")\n");
  std::printf("descriptors %.2f ms per scan, clustering %.1f ms", 1e3 * descriptor_s / static_cast<double>(files.size()),
              1e3 * cluster_s);
  if (without_cells > 0) std::printf("; %zu scans without NDT cells", without_cells);
  std::printf("\n");
  if (!args.labels_csv.empty()) evaluate(categories, descriptors, files, seqs, args.labels_csv);
  std::printf("wrote %s/%s\n", args.out_dir.c_str(), wrote.c_str());
  return 0;
}

}  // namespace

Tool add_places(CLI::App& app) {
  auto* command = app.add_subcommand("places", "group single scans into place categories (NDT histograms, hierarchical k-means++)");
  auto args = std::make_shared<PlacesArgs>();
  command->add_option("SCAN", args->scans, "scan files (.pcd/.ply), each in its sensor frame");
  command->add_option("--scans", args->scans_dir, "folder of scans (all .pcd/.ply in it, sorted by name)");
  command->add_option("--delta", args->delta, "sensitivity: a split is kept while its children's centres are farther apart; smaller gives more categories")
      ->required();
  command->add_option("--out", args->out_dir, "output folder")->required();
  command->add_option("--poses", args->poses_tum, "TUM trajectory: scan NNNNNN at line NNNNNN's pose, for positions.png");
  command->add_option("--map", args->map_yaml, "map (map_server YAML) drawn under positions.png, e.g. the simulator's ground_truth/map.yaml");
  command->add_option("--labels", args->labels_csv, "ground-truth labels CSV with a seq column (the simulator's robotK/places.csv): prints adjusted Rand indices");
  command->add_option("--every", args->every, "use every N-th scan")->capture_default_str();
  command->add_option("--descriptor", args->descriptor,
                      "ndt_histogram (the seed's) or ndt_histogram+openness (with the free-space signature)")
      ->capture_default_str();
  command->add_option("--openness-weight", args->options.openness_weight,
                      "openness's share of the combined descriptor, in (0, 1)")
      ->capture_default_str();
  command->add_option("--cell", args->options.ndt.cell_m, "NDT cell edge, m")->capture_default_str();
  command->add_option("--tie-ratio", args->options.ndt.perpendicular_tie_ratio,
                      "near-tie of two wall directions ~90 deg apart: the rival's share of the dominant one's cells "
                      "from which the nearer walls decide (0: off)")
      ->capture_default_str();
  return {command, [=] { return run_places(*args); }};
}

}  // namespace semmap::tools
