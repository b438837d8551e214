// prism cube-info FILE: the header of a cube file, whether its checksum holds,
// and what the decoded cube holds (loaded size; a moment cube's constraints).
#include <CLI/CLI.hpp>
#include <cinttypes>
#include <algorithm>
#include <cstdio>

#include "tools/commands.h"
#include "uplift/builtin_cubes.h"
#include "uplift/cube_file.h"
#include "common/error.h"
#include "uplift/moment_cube.h"
#include "uplift/sigmoid_cube.h"
#include "uplift/spectra_csv.h"

namespace prism::cli {

void add_cube_info_command(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand("cube-info", "Print a cube file's header and verify its checksum");
  sub->add_option("file", *file, "cube file")->required();
  sub->callback([file] {
    std::string bytes;
    if (const auto* b = builtin_cube(*file)) bytes.assign(b->data(), b->size());
    else bytes = read_text_file(*file, size_t(4) << 30);
    const DecodedCube d = decode_cube(bytes, *file, /*verify_checksum=*/false);
    const CubeHeader& h = d.header;
    std::printf("file:        %s (%zu bytes)\n", file->c_str(), bytes.size());
    std::printf("format:      PRISMCUB version %u\n", d.version);
    std::printf("model:       %s\n", model_name(h.model));
    std::printf("space:       %s\n", rgb_space(h.space).name);
    std::printf("resolution:  %d^3 lattice points\n", h.res);
    std::printf("illuminant:  %s\n", h.illuminant.c_str());
    std::printf("observer:    %s\n", cube_observer(h).c_str());  // issue 34: fitted for
    if (h.model == CubeModel::Moment) std::printf("max ΔE:      %g\n", h.max_delta_e);
    std::printf("settings:    %s\n", h.settings.c_str());
    std::printf("payload:     %zu bytes\n", d.payload.size());
    std::printf("checksum:    %016" PRIx64 " %s\n", d.stored_checksum,
                d.checksum_ok() ? "ok" : "MISMATCH (file corrupted)");
    if (!d.checksum_ok()) throw Error(*file + ": checksum mismatch: the file is corrupted");
    if (h.model == CubeModel::Sigmoid) {
      const SigmoidCube c = SigmoidCube::decode(bytes, *file);
      std::printf("loaded:      %zu bytes\n", c.memory_bytes());
      return;
    }
    const MomentCube c = MomentCube::decode(bytes, *file);
    std::printf("loaded:      %zu bytes\n", c.memory_bytes());
    std::printf("structure:   %s", c.structure() == CubeStructure::Adaptive ? "adaptive" : "uniform");
    if (c.structure() == CubeStructure::Adaptive) std::printf(" (octree depth limit %d)", c.max_depth());
    std::printf("\n");
    const std::vector<size_t> cells = c.tree().res() ? c.tree().cells_per_depth()
                                                     : std::vector<size_t>{size_t(h.res - 1) * (h.res - 1) * (h.res - 1)};
    size_t all_cells = 0;
    for (size_t n : cells) all_cells += n;
    std::printf("cells:       %zu (per depth:", all_cells);
    for (size_t dpt = 0; dpt < cells.size(); ++dpt) std::printf(" %zu:%zu", dpt, cells[dpt]);
    std::printf("; %zu refined voxels)\n", c.tree().refined().size());
    size_t hanging = 0;
    for (size_t p = 0; p < c.point_count(); ++p) hanging += c.tree().res() && c.tree().hanging(p);
    std::printf("points:      %zu (%zu top lattice, %zu fine, %zu of them hanging)\n", c.point_count(),
                size_t(h.res) * h.res * h.res, c.point_count() - size_t(h.res) * h.res * h.res, hanging);
    std::printf("representations: %zu\n", c.representation_count());
    size_t seeded = 0, sum_count = 0;
    int min_count = 1 << 30, max_count = 0;
    std::string others, seeded_names;
    for (size_t i = 0; i < c.constraint_names().size(); ++i) {
      if (const SeedRep* sd = c.seed(i)) {
        ++seeded;
        seeded_names += (seeded_names.empty() ? "" : ", ") + c.constraint_names()[i];
        sum_count += sd->count;
        min_count = std::min<int>(min_count, sd->count);
        max_count = std::max<int>(max_count, sd->count);
        continue;
      }
      std::string why;
      switch (c.constraint_status()[i]) {
        case ConstraintStatus::Collision: why = " (collision)"; break;
        case ConstraintStatus::OutsideCube: why = " (outside the cube)"; break;
        case ConstraintStatus::Metamer: why = " (metamer of " + c.constraint_names()[c.metamer_of(i)] + ")"; break;
        default: break;
      }
      others += (others.empty() ? "" : ", ") + c.constraint_names()[i] + why;
    }
    std::printf("constraints: %zu, %zu seeded, %zu not seeded", c.constraint_names().size(), seeded,
                c.constraint_names().size() - seeded);
    if (seeded) std::printf(" (|c| %d..%d, mean %.1f)", min_count, max_count, double(sum_count) / seeded);
    std::printf("\n");
    if (!seeded_names.empty()) std::printf("seeded:      %s\n", seeded_names.c_str());
    if (!others.empty()) std::printf("not seeded:  %s\n", others.c_str());
  });
}

}  // namespace prism::cli
