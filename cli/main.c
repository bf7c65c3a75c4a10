/* main.c: the squeal command line -- dispatches to the subcommands. */
#include "cli.h"

#include <stdio.h>
#include <string.h>

static const cli_command commands[] = {
    {"minimal", "Lumped squeal models: the seed-000 two-DOF drum shoe or the pad-on-belt model.",
     "CONFIG.yaml [--set key.path=VALUE]... [--out DIR] [--json] [--quiet]",
     "Complex eigenvalue analysis over the friction sweep (frequency, real part, damping ratio\n"
     "zeta = -Re/|lambda|, instability), the critical friction coefficient by bisection, and a\n"
     "nonlinear Dormand-Prince 5(4) transient with limit cycle, growth rate and Welch PSD.\n\n"
     "  --set key.path=VALUE  override a config value (VALUE is YAML: --set shoe.inertia_kgm2=[2e-4,3e-4])\n"
     "  --out DIR             write minimal.json, CSV tables and PNG plots into DIR\n"
     "  --json                print the JSON result (format squeal.minimal/1) on stdout\n"
     "  --quiet               no progress messages on stderr\n\n"
     "Example: squeal minimal vehicle_configs/drum_shoe_2dof.yaml --set contact.friction_coefficient=0.45",
     cmd_minimal, NULL, 1},
    {"vehicle", "3-DOF yaw-lateral-roll vehicle model: a_y, roll, LTR and wheel-centre loads.",
     "CONFIG.yaml [--set key.path=VALUE]... [--case NAME] [--out DIR] [--json] [--quiet]",
     "For every load case (speed, brake pressure, steering-wheel angle): road-wheel angles with\n"
     "Ackermann, lateral acceleration, yaw rate, roll angle, the load transfer ratio from the tyre\n"
     "loads (seed 001 eq. 3) and from the roll states (eq. 5 and eq. 4), and the six-axis loads\n"
     "at all four wheel centres (measured loads from the config win and are marked).\n\n"
     "  --case NAME           only this load case\n"
     "  --out DIR             write vehicle.json, CSV tables, LTR/roll and steer-response plots\n"
     "  --json                print the JSON result (format squeal.vehicle/1) on stdout\n"
     "  --set, --quiet        as for every command\n\n"
     "Example: squeal vehicle vehicle_configs/compact_ehps.yaml --case right_480",
     cmd_vehicle, NULL, 1},
    {"modes", "Real modes of an Abaqus-style .inp model (CHOLMOD + block shift-invert Lanczos, or ARPACK).",
     "CONFIG.yaml [--set key.path=VALUE]... [--out DIR] [--json] [--quiet]",
     "CONFIG gives mesh.inp (relative to the config), mesh.units (SI or mm-N-t-s), modes.count,\n"
     "modes.f_max_hz and extra boundary conditions. Prints each mode's frequency and residual\n"
     "||K phi - w^2 M phi|| / ||K phi||.\n\n"
     "  --out DIR             write modes.json, modes.csv and modes.vtu (ParaView)\n"
     "  --json                print the JSON result (format squeal.modes/1) on stdout\n\n"
     "Example: squeal modes vehicle_configs/benchmarks/disc_modes.yaml",
     cmd_modes, NULL, 1},
    {"condense", "Static condensation of a part's stiffness onto coupling reference nodes.",
     "CONFIG.yaml --out DIR [--set key.path=VALUE]... [--json] [--quiet]",
     "CONFIG as for `squeal modes`, plus condense.couplings (comma-separated CONSTRAINT NAMEs of\n"
     "kinematic couplings). Writes the 6n x 6n stiffness K_c = K_rr - K_ri K_ii^-1 K_ir in the\n"
     "versioned text format squeal.condensed/1 (condense.file in --out DIR). The result must be\n"
     "a part's stiffness: symmetric, positive semi-definite, its motions without energy rigid-body\n"
     "motions; a part without supports needs condense.free_free: true.",
     cmd_condense, NULL, 1},
    {"mbd", "McPherson front axle on ODE: connection-point motion and wrenches per load case.",
     "CONFIG.yaml [--set key.path=VALUE]... [--case NAME] [--out DIR] [--json] [--quiet]",
     "Both corners on a K&C rig (chassis fixed), the case's wheel-centre loads (measured or from\n"
     "the vehicle model) and steering-wheel angle; quasi-static equilibrium by damped ODE stepping\n"
     "(dWorldStep) to the configured residual. Per connection point: design position, displacement\n"
     "(mm) and rotation (rad), their elastic part (flexible LCA, tie rod, strut, knuckle) and the\n"
     "joint or bushing wrench.\n\n"
     "  --out DIR   mbd.json, mbd.bridge (squeal.bridge/1: vehicle and knuckle frames, for the FE),\n"
     "              mbd_table2.csv (seed 001 Table 2 layout, seed values beside ours)\n"
     "  --json      the JSON result (format squeal.mbd/1) on stdout",
     cmd_mbd, NULL, 1},
    {"kc", "Kinematics and compliance of the front axle (seed 001 Table 4).",
     "CONFIG.yaml [--set key.path=VALUE]... [--out DIR] [--json] [--quiet]",
     "Wheel-centre vertical rate per side (parallel travel), roll stiffness, steering ratio per\n"
     "side and Ackermann, toe and camber against travel, lateral-force and aligning-torque\n"
     "compliance steer.\n\n"
     "  --out DIR   kc.json, kc_travel.csv, kc_travel.png\n"
     "  --json      the JSON result (format squeal.kc/1) on stdout",
     cmd_kc, NULL, 1},
    {"cea", "Disc-pad complex eigenvalue analysis: pressed contact, Sq, unstable modes over mu.",
     "CONFIG.yaml [--set key.path=VALUE]... [--out DIR] [--json] [--quiet]",
     "Any .inp whose surfaces name the disc's rubbing faces, the pads' friction faces and the pressure\n"
     "faces: brake pressure, penalty contact solved by an active set (frictionless, or sliding with\n"
     "contact.friction_coefficient), held connection points and a hub load, per pad the pressure\n"
     "(Sq, contact ratio, normal force, centre of pressure), real modes of K + K_n, and for each mu\n"
     "the friction stiffness mu k_n t n^T projected on them and the state-space eigenvalues, with the\n"
     "materials' structural damping (loss factors: *DAMPING, STRUCTURAL= or damping.loss_factors).\n\n"
     "  --out DIR   cea.json, cea_modes.csv, pad_pressure.csv/png (pressure map), root_locus.png,\n"
     "              stability_map.csv/png with map.enabled (unstable modes over mu, pressure, speed),\n"
     "              stability_map_band.csv/png (every mode in map.band_hz, the moan band, unstable coloured),\n"
     "              cea_pressure.vtu, cea_modes_mu*.vtu (unstable complex modes, real and imaginary)\n"
     "  --json      the JSON result (format squeal.cea/1) on stdout\n\n"
     "Example: squeal cea vehicle_configs/benchmarks/disc_pad.yaml",
     cmd_cea, NULL, 1},
    {"run", "The whole pipeline per load case: vehicle -> MBD -> bridge -> FE corner (Sq, CEA) -> report.",
     "CONFIG.yaml [--set key.path=VALUE]... [--case NAME]... [--out DIR] [--resume] [--jobs N] [--json] [--quiet]",
     "CONFIG is a vehicle config (vehicle_configs/compact_ehps.yaml) whose pipeline.* keys name the FE\n"
     "corner study and the knuckle condensation. The knuckle is condensed and given to the MBD (one\n"
     "knuckle in both models); then for every load case: the vehicle's steady state, the McPherson\n"
     "axle's equilibrium, the bridge file (knuckle-frame displacements), the FE corner with its\n"
     "connection points at those displacements (contact, Sq, real modes, CEA over mu). Each case\n"
     "ends with DIR/cases/NAME/case.json, written atomically; the report is built from those files.\n\n"
     "  --set corner.KEY=V    override a key of the corner study (e.g. corner.mesh.inp=...)\n"
     "  --set KEY=V           override a key of the vehicle config\n"
     "  --case NAME           only this case (repeat it for several)\n"
     "  --out DIR             the run directory (default squeal_run): report.html, report_*.csv,\n"
     "                        report.json, plots, cases/NAME/ (bridge.txt, case.json, cea.json, maps, VTU,\n"
     "                        timing.csv: each stage's seconds)\n"
     "  --resume              keep the cases DIR already has (an interrupted run carries on)\n"
     "  --json                print report.json on stdout\n\n"
     "A sweep's cases start from its basis case (pipeline.reuse, default true): the reference case\n"
     "(else the first straight one) runs first and writes DIR/basis.bin; every other case starts its\n"
     "static step from that contact state; its real modes are solved afresh by block Lanczos, or with\n"
     "corner.cea.ritz_tol > 0 by subspace iteration from the basis' modes (accepted when every\n"
     "residual is at most corner.cea.ritz_tol, else Lanczos afresh).\n\n"
     "Under mpirun (or srun) the cases spread over the ranks; rank 0 prepares and reports.\n\n"
     "Example: squeal run vehicle_configs/compact_ehps.yaml --out build/run\n"
     "         mpirun -n 4 build/squeal run vehicle_configs/compact_ehps.yaml --out build/run",
     cmd_run, "squeal_run", 0},
    {"study", "A parameter study: the pipeline at every point of a grid or a Latin hypercube of config keys.",
     "CONFIG.yaml --vary KEY=V1,V2,... [--vary ...] [--sample N [--seed S]] [--set key.path=VALUE]... "
     "[--case NAME] [--out DIR] [--resume] [--jobs N] [--json] [--quiet]",
     "Each point is a squeal run of CONFIG with the point's values as --set assignments, in\n"
     "DIR/points/pNNN/ (its cases, report). Any key --set takes can vary: the vehicle's\n"
     "(brake.front.piston_diameter_mm), the pipeline's (pipeline.corner_level) or the corner study's\n"
     "(corner.joints.ears.friction_coefficient). Every value is checked against its schema before\n"
     "the first point runs. Corners of the same dimensions are meshed once (DIR/meshes/), the knuckle\n"
     "condensed once.\n\n"
     "  --vary KEY=V1,V2,...  a key's values (commas inside [...], {...} or quotes belong to a value);\n"
     "                        the points are the full grid of every key's values, the first key slowest\n"
     "  --vary KEY=LO..HI     a range, sampled (--sample)\n"
     "  --sample N            a Latin hypercube of N points instead of the grid: each range in N strata,\n"
     "                        each stratum once (a random place in it); a listed key's values each\n"
     "                        about N/L times, in a random order\n"
     "  --seed S              the sample's seed (default 1): the same seed, the same points\n"
     "  --out DIR             the study (default squeal_study): study.csv (a row per point, case and\n"
     "                        pad), study.json, study_KEY.png (Sq, contact ratio and the strongest\n"
     "                        growth against each key), study_points.csv, points/pNNN/\n"
     "  --resume              keep the points' finished cases (the same --vary, --sample and --seed)\n"
     "  --jobs N              the points' cases by N worker processes (every point's corner meshed\n"
     "                        first, then all of them at once)\n"
     "  --json                print study.json on stdout\n\n"
     "Example: squeal study vehicle_configs/compact_ehps.yaml --case right_480_measured \\\n"
     "           --vary corner.joints.ears.friction_coefficient=0.15,0.3,0.45 \\\n"
     "           --vary brake.front.piston_diameter_mm=51,54,57 --out build/study",
     cmd_study, "squeal_study", 0},
    {"corner", "The brake-corner FE model of a vehicle config's brake.front dimensions (Gmsh).",
     "CONFIG.yaml [--set key.path=VALUE]... [--out DIR] [--quiet]",
     "Meshes the corner recipe (pipeline.corner_geo, default data/meshes/corner.geo) with Gmsh at\n"
     "pipeline.corner_level (coarse, medium, fine, draft) with the disc, pad, lining, backplate and piston\n"
     "dimensions of brake.front, as squeal run does before its cases: solid or vented disc with hat,\n"
     "pads, piston, floating caliper, bracket, hub and the knuckle, joined by corner_model.inp.\n\n"
     "  --out DIR   corner.inp (the model: mesh, joint reference nodes, materials and joints),\n"
     "              corner_mesh.inp, corner_ref.inp, corner.params, gmsh.log (default squeal_corner)\n\n"
     "Example: squeal corner vehicle_configs/compact_ehps.yaml --set brake.front.piston_diameter_mm=54",
     cmd_corner, "squeal_corner", 0},
    {"compare", "Two load cases side by side (straight against turning): pressure, Sq, modes, deflection.",
     "CONFIG.yaml|RUN_DIR CASE_A CASE_B [--set key.path=VALUE]... [--out DIR] [--quiet]",
     "Writes DIR/compare.html and compare.csv: LTR, roll, clamp force, per pad Sq, mean pressure,\n"
     "contact ratio, normal force, centre of pressure, the knuckle deflection angles, the number of\n"
     "unstable modes per mu (each row a, b and b - a), both pressure maps and the unstable modes.\n"
     "The comparison reads the cases' files only:\n\n"
     "  squeal compare RUN_DIR CASE_A CASE_B         two cases of a finished run (DIR default RUN_DIR);\n"
     "                                                nothing is computed\n"
     "  squeal compare CASE_DIR_A CASE_DIR_B         two case directories (RUN/cases/NAME), of one run\n"
     "                                                or two (DIR default squeal_compare)\n"
     "  squeal compare CONFIG.yaml CASE_A CASE_B     the cases DIR (default squeal_compare) lacks are run\n"
     "                                                first, as squeal run does; those it has are kept\n\n"
     "Example: squeal compare build/demo straight right_480_measured\n"
     "         squeal compare runA/cases/straight runB/cases/straight --out build/joints\n",
     cmd_compare, "squeal_compare", 0},
    {"mac", "MAC matrices between the complex modes of two finished runs (seed 001 eq. 8).",
     "RUN_A RUN_B|ODS.csv [--set ods.rotation_deg=[A,B,C]] [--set ods.origin_m=[X,Y,Z]] [--out DIR] [--json]",
     "RUN_A and RUN_B are case directories of squeal run (cases/NAME) or squeal cea --out directories,\n"
     "or their modes_shapes.bin files: every complex mode's shape at the tracking points\n"
     "(output.mode_shape_nodes nodes spread over the mesh). At each mu the two share, the MAC\n"
     "|a^H W b|^2 / ((a^H W a)(b^H W b)) with W the mass matrix's diagonal at those points.\n\n"
     "  --out DIR   mac.json (each mode of RUN_A: its best match in RUN_B), mac_muMU.csv (the\n"
     "              matrices), mac_muMU.png (default squeal_mac)\n"
     "  --json      mac.json on stdout\n\n"
     "With a measured operating deflection shape as CSV instead of RUN_B (columns point, node or\n"
     "x_m, y_m, z_m, direction (x, y, z, -x, -y, -z), re, im; pipeline/ods.c): each point at the\n"
     "nearest tracking point (distance in ods_points.csv), the MAC over the measured directions\n"
     "with every mode at each mu (mac_ods.csv, mac.json: the best per mu). The points and directions\n"
     "are in the mesh's frame unless the measurement's frame is given:\n\n"
     "  --set ods.rotation_deg=[A,B,C]  its axes turned by A, B, C degrees about the mesh's x, y, z\n"
     "                                  (in that order): x_mesh = Rz(C) Ry(B) Rx(A) x + origin\n"
     "  --set ods.origin_m=[X,Y,Z]      its origin in the mesh frame, m\n\n"
     "Example: squeal mac build/demo/cases/straight build/demo/cases/right_480_measured",
     cmd_mac, "squeal_mac", 1},
};
#define NCOMMANDS (sizeof commands / sizeof commands[0])

static void help(FILE *f)
{
    size_t i;
    fprintf(f, "squeal %s -- steering brake squeal prediction\n\n"
               "usage: squeal <command> CONFIG.yaml [--set key.path=VALUE]... [--out DIR] [--json]\n"
               "       squeal <command> --help\n\ncommands:\n", SQ_VERSION);
    for (i = 0; i < NCOMMANDS; i++) fprintf(f, "  %-10s %s\n", commands[i].name, commands[i].summary);
    fprintf(f, "\nexit codes: 0 ok, 1 bad input, 2 numerical failure, 3 input/output error\n");
}

/* Runs cmd. Its output directory is checked before any work (a run of minutes must not end in
 * "cannot write"); a command that writes a set of files (cmd->staged) writes it into a stage that
 * takes its place only once the command has succeeded (core/outset.c), so a failed or killed
 * command leaves --out as it was. */
static int run_command(const cli_command *cmd, cli_opts *o)
{
    const char *out = o->out ? o->out : cmd->default_out;
    sq_outset os;
    sq_error err;
    int rc;
    sq_error_clear(&err);
    if (!out) return cmd->run(o);
    if ((rc = sq_out_dir_check(out, &err)) != SQ_OK) return cli_fail(&err, rc);
    if (!cmd->staged || o->worker) return cmd->run(o);
    if ((rc = sq_outset_begin(&os, out, &err)) != SQ_OK) return cli_fail(&err, rc);
    o->out = os.stage;
    o->out_shown = os.dir;
    if ((rc = cmd->run(o)) != 0) {
        sq_outset_abort(&os);
        return rc;
    }
    if ((rc = sq_outset_commit(&os, &err)) != SQ_OK) return cli_fail(&err, rc);
    if (!o->quiet) fprintf(stderr, "squeal: results written to %s/\n", os.dir);
    return 0;
}

/* Under an MPI launcher every rank runs this; run and study spread their cases over the ranks,
 * any other command runs on rank 0 alone. */
static int dispatch(int argc, char **argv);

int main(int argc, char **argv)
{
    cli_mpi_start(&argc, &argv);
    return cli_mpi_end(dispatch(argc, argv));
}

static int dispatch(int argc, char **argv)
{
    size_t i;
    if (cli_mpi_rank() > 0 && !(argc >= 2 && (!strcmp(argv[1], "run") || !strcmp(argv[1], "study")))) return 0;
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") ||
        !strcmp(argv[1], "help")) {
        help(argc < 2 ? stderr : stdout);
        return argc < 2 ? 1 : 0;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("squeal %s\n", SQ_VERSION);
        return 0;
    }
    for (i = 0; i < NCOMMANDS; i++)
        if (!strcmp(argv[1], commands[i].name)) {
            cli_opts o;
            if (cli_parse(&commands[i], argc - 2, argv + 2, &o) != 0) return 1;
            if (o.help) {
                cli_command_help(&commands[i]);
                return 0;
            }
            return run_command(&commands[i], &o);
        }
    fprintf(stderr, "squeal: unknown command '%s'\n\n", argv[1]);
    help(stderr);
    return 1;
}
