#include "commands.hpp"

#include <fstream>
#include <iostream>

#include "command_line.hpp"
#include "core/error.hpp"
#include "pipeline/commands.hpp"

namespace octometric::app {
namespace {

void run_surface(const Invocation& inv) {
  pipeline::surface_command(inv.input, inv.out_dir, inv.options);
}

void run_octree(const Invocation& inv) {
  pipeline::octree_command(inv.input, inv.out_dir, inv.options);
}

void run_skeleton(const Invocation& inv) {
  pipeline::skeleton_command(inv.input, inv.out_dir, inv.options);
}

void run_run(const Invocation& inv) {
  pipeline::run_command(inv.input, inv.out_dir, inv.options,
                        inv.exports_requested ? &inv.exports : nullptr);
}

void run_hex(const Invocation& inv) {
  pipeline::hex_command(inv.input, inv.surface, inv.out_dir, inv.options);
}

void run_tet(const Invocation& inv) {
  pipeline::tet_command(inv.input, inv.field, inv.out_dir, inv.options);
}

void run_export(const Invocation& inv) {
  pipeline::export_command(inv.input, inv.out_dir, inv.exports);
}

void run_query(const Invocation& inv) {
  if (inv.points.empty()) {
    pipeline::query_command(inv.input, std::cin, "stdin", inv.interpolation, std::cout);
    return;
  }
  std::ifstream points(inv.points);
  if (!points) throw BadInput(inv.points + ": cannot open points file");
  pipeline::query_command(inv.input, points, inv.points, inv.interpolation, std::cout);
}

using S = Stage;

const Command kCommands[] = {
    {"surface",
     "INPUT --out DIR [options]",
     "read, weld, clean, orient and check the surface; find sharp features and patches; "
     "estimate curvature per patch. Writes DIR/surface.vtp and DIR/summary.json.",
     {S::surface, S::curvature},
     kOut | kConfig,
     "INPUT",
     run_surface},
    {"octree",
     "INPUT --out DIR [options]",
     "the surface stage, then the digital-topology octree: curvature refinement, 2:1 balance, "
     "classification, separation criterion. Writes DIR/surface.vtp, DIR/octree.vtu and "
     "DIR/summary.json.",
     {S::surface, S::curvature, S::octree},
     kOut | kConfig,
     "INPUT",
     run_octree},
    {"skeleton",
     "INPUT --out DIR [options]",
     "the octree stage, then the chessboard distance transform, the medial-axis skeleton with "
     "separation-angle pruning, and the thickness field. Writes DIR/surface.vtp, DIR/octree.vtu "
     "(with delta, thickness and skeleton flags), DIR/skeleton.vtu and DIR/summary.json.",
     {S::surface, S::curvature, S::octree, S::skeleton},
     kOut | kConfig,
     "INPUT",
     run_skeleton},
    {"run",
     "INPUT --out DIR [options]",
     "every stage up to the metric field: the skeleton stage, the size sources (sizing.*, off "
     "by default), then boundary metrics, diffusion and gradation. Writes DIR/field.omf, "
     "DIR/metric.vtu, DIR/surface.vtp, DIR/skeleton.vtu and DIR/summary.json. With --hex.grid "
     "N, --hex.grid-from-field or --hex.refine R it goes on to the overlay hex mesh (see hex); "
     "with --export.formats it exports the field too (see export).",
     {S::surface, S::curvature, S::octree, S::skeleton, S::sizing, S::metric, S::hex, S::exports},
     kOut | kConfig,
     "INPUT",
     run_run},
    {"hex",
     "FIELD.omf --surface INPUT --out DIR [options]",
     "the overlay hex mesh from a saved field: an N^3 grid (--hex.grid, default 100, or "
     "--hex.grid-from-field) or a coarse grid refined by pillowing and dicing (--hex.refine), "
     "spring relocation in the metric, the hexes inside INPUT's solid (INPUT is prepared again "
     "with the surface options). Writes DIR/overlay.vtu, DIR/hex_interior.vtu, "
     "DIR/hex_interior_before.vtu (unrelocated) and DIR/summary.json.",
     {S::surface, S::curvature, S::hex},
     kOut | kConfig | kSurface,
     "FIELD",
     run_hex},
    {"tet",
     "INPUT --field FIELD.omf --out DIR [options]",
     "a quality tetrahedral mesh of INPUT (TetGen) whose edge lengths follow FIELD's isotropic "
     "size (or its smallest size everywhere: --tet.uniform). Writes DIR/tets.vtu and "
     "DIR/summary.json (element count, edge length / size, quality).",
     {S::surface, S::curvature, S::tet},
     kOut | kConfig | kField,
     "INPUT",
     run_tet},
    {"export",
     "FIELD.omf --out DIR [--export.formats LIST] [options]",
     "the field for other meshers, on a conforming tetrahedralisation of its octree: Gmsh .pos "
     "(TS/SS views) and .msh 4.1 (node data, a PostView background field), MMG .mesh + .sol, "
     "TetGen .b.node/.b.ele/.b.mtr (--export.formats, default all). `run` writes them too when "
     "--export.formats is given.",
     {S::exports},
     kOut | kConfig,
     "FIELD",
     run_export},
    {"query",
     "FIELD.omf [--points FILE] [--interpolation cell|log-euclidean]",
     "the metric at each `x y z` line (stdin by default): six components and three sizes per "
     "line.",
     {},
     kPoints | kInterpolation,
     "FIELD",
     run_query},
};

}  // namespace

std::span<const Command> commands() {
  return kCommands;
}

const Command* find_command(std::string_view name) {
  for (const Command& c : kCommands)
    if (c.name == name) return &c;
  return nullptr;
}

}  // namespace octometric::app
