/* magfold mesh PATTERN [-o mesh.msh] [--vtu mesh.vtu] [--no-air] [--order 1|2] [--quads]
 *                      [--dof-density D] [--air-box RX,RY] [--plot mesh.png|svg]
 *      magfold mesh PATTERN --dim 3 [--vtu mesh.vtu] [--order 1|2] [--layers N] [--size MM]
 * Mesh a strip pattern's cross-section (CGAL partition + gmsh), or with --dim 3 its solid
 * (gmsh, OpenCASCADE), print a summary.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_mesh.h"
#include "mf_mesh_io.h"
#include "mf_mesh3d.h"

static int num_arg(const char *opt, const char *s, double lo, double hi, double *v) {
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  if (end == s || *end || errno || !isfinite(*v) || *v < lo || *v > hi)
    return cli_usage_error("mesh: %s %s: expected a number in [%g, %g]", opt, s, lo, hi);
  return 0;
}

static void print_groups(const mf_mesh *m) {
  mf_mesh_data d;
  mf_mesh_view(m, &d);
  printf("  regions      ");
  for (int r = 0; r < d.n_regions; ++r) {
    int n = 0;
    for (int e = 0; e < d.n_elements; ++e) n += d.elem_region[e] == r;
    printf("%s%s (%d)", r ? ", " : "", d.region_name[r], n);
  }
  printf("\n  pieces       ");
  for (int p = 0; p < d.n_pieces; ++p) printf("%s%s", p ? ", " : "", d.piece_name[p]);
  printf("\n  edge groups  ");
  for (int g = 0; g < d.n_groups; ++g) {
    int n = 0;
    for (int i = 0; i < d.n_edges; ++i) n += d.edge_group[i] == g;
    printf("%s%s (%d)", g ? ", " : "", d.group_name[g], n);
  }
  printf("\n");
}

/* the 3D mesh's summary: counts, regions with their volumes, groups with their areas */
static void print_mesh3d(const mf_pattern *p, const char *path, const mf_mesh3d *m, const mf_mesh3d_info *info) {
  mf_mesh3d_data d;
  mf_mesh3d_view(m, &d);
  if (d.type == MF_ELEM3_WEDGE18) {   /* a sheet */
    printf("%s (%s): 18-node wedges (3D sheet)\n", mf_pattern_name(p), path);
    printf("  sizes        %.3f mm in the panels, %.3f mm in the creases; %d node levels (thinnest crease %.3f mm)\n",
           info->h * 1e3, info->h_crease * 1e3, info->levels, info->thinnest * 1e3);
    printf("  elements     %d over %d gmsh surfaces\n", d.n_elements, info->volumes);
  } else {
    printf("%s (%s): %s tetrahedra (3D)\n", mf_pattern_name(p), path, d.nodes_per_element == 10 ? "P2 (10-node)" : "P1");
    printf("  sizes        %.3f mm everywhere (thinnest layer %.3f mm)\n", info->h * 1e3, info->thinnest * 1e3);
    printf("  elements     %d in %d gmsh volumes\n", d.n_elements, info->volumes);
  }
  printf("  nodes        %d; displacement DoFs %ld\n", d.n_nodes, 3L * d.n_nodes);
  printf("  regions      ");
  for (int r = 0; r < d.n_regions; ++r) {
    int n = 0;
    for (int e = 0; e < d.n_elements; ++e) n += d.elem_region[e] == r;
    printf("%s%s (%d)", r ? ", " : "", d.region_name[r], n);
  }
  printf("\n  face groups  ");
  for (int g = 0; g < d.n_groups; ++g) {
    int n = 0;
    for (int f = 0; f < d.n_faces; ++f) n += d.face_group[f] == g;
    printf("%s%s (%d)", g ? ", " : "", d.group_name[g], n);
  }
  printf("\n  time         %.3f s\n", info->seconds);
}

/* magfold mesh PATTERN --dim 3 */
static int mesh3d(const char *pattern_path, const char *vtu, int order, int layers, double size_mm) {
  int err = 0;
  mf_pattern *p = NULL;
  mf_mesh3d *m = NULL;
  mf_mesh3d_options o;
  mf_mesh3d_info info;
  mf_mesh3d_options_default(&o);
  o.order = order;
  o.layers = layers;
  o.h = size_mm * 1e-3;
  const char *inputs[] = {pattern_path, NULL};
  const cli_output outs[] = {{"--vtu", vtu, CLI_OUT_VTU}};
  MF_CALL_GOTO(cli_check_outputs(outs, 1, inputs));
  MF_CALL_GOTO(mf_pattern_read(pattern_path, &p));
  MF_CALL_GOTO(mf_mesh3d_build(p, &o, &m, &info));
  if (vtu) MF_CALL_GOTO(mf_mesh3d_write_vtu(m, vtu));
  print_mesh3d(p, pattern_path, m, &info);
  if (vtu) printf("  wrote        %s\n", vtu);
done:
  mf_mesh3d_destroy(&m);
  mf_pattern_destroy(&p);
  return err ? cli_fail(err) : 0;
}

int cmd_mesh(int argc, char **argv) {
  int err = 0, rc = 0, quiet = 0, dim = 2, layers3 = 0, only2d = 0;
  double size3 = 0.0;
  const char *pattern_path = NULL, *msh = NULL, *vtu = NULL, *png = NULL;
  mf_pattern *p = NULL;
  mf_mesh *m = NULL;
  mf_mesh_options o;
  mf_mesh_info info;
  mf_mesh_stats s;
  mf_mesh_options_default(&o);
  for (int i = 1; i < argc; ++i) {
    const char *a = argv[i];
    int has = i + 1 < argc;
    double v;
    if (strcmp(a, "-o") == 0 && has) msh = argv[++i];
    else if (strcmp(a, "--vtu") == 0 && has) vtu = argv[++i];
    else if (strcmp(a, "--plot") == 0 && has) png = argv[++i];
    else if (strcmp(a, "--dim") == 0 && has) {
      const char *s2 = argv[++i];
      if (strcmp(s2, "2") && strcmp(s2, "3")) return cli_usage_error("mesh: --dim %s: expected 2 or 3", s2);
      dim = s2[0] - '0';
    } else if (strcmp(a, "--size") == 0 && has) {
      if ((rc = num_arg(a, argv[++i], 1e-3, 1e3, &v))) return rc;
      size3 = v;
    } else if (strcmp(a, "--no-air") == 0) o.no_air = only2d = 1;
    else if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0) quiet = 1;
    else if (strcmp(a, "--quads") == 0) o.quads = only2d = 1;
    else if (strcmp(a, "--q8") == 0) { o.quads = 1; o.serendipity = 1; only2d = 1; }
    else if (strcmp(a, "--order") == 0 && has) {
      const char *s2 = argv[++i];
      if (strcmp(s2, "1") && strcmp(s2, "2")) return cli_usage_error("mesh: --order %s: expected 1 or 2", s2);
      o.order = s2[0] - '0';
    } else if (strcmp(a, "--dof-density") == 0 && has) {
      if ((rc = num_arg(a, argv[++i], 1e-3, 1e4, &v))) return rc;
      o.dof_density = v;
      only2d = 1;
    } else if (strcmp(a, "--interface-factor") == 0 && has) {
      if ((rc = num_arg(a, argv[++i], 0.05, 1, &v))) return rc;
      o.interface_factor = v;
      only2d = 1;
    } else if (strcmp(a, "--crease-factor") == 0 && has) {
      if ((rc = num_arg(a, argv[++i], 0.05, 1, &v))) return rc;
      o.crease_factor = v;
      only2d = 1;
    } else if (strcmp(a, "--layers") == 0 && has) {
      if ((rc = num_arg(a, argv[++i], 0, 64, &v))) return rc;
      o.layers = layers3 = (int)v;
      if (o.layers != v) return cli_usage_error("mesh: --layers %s: expected a whole number from 0 to 64", argv[i]);
    } else if (strcmp(a, "--air-box") == 0 && has) {
      const char *s2 = argv[++i];
      char *end;
      errno = 0;
      double rx = strtod(s2, &end), ry;
      if (end == s2 || *end != ',') return cli_usage_error("mesh: --air-box %s: expected RX,RY (box / model size)", s2);
      const char *s3 = end + 1;
      ry = strtod(s3, &end);
      if (end == s3 || *end || errno || !(rx >= 1 && rx <= 1000) || !(ry > 1 && ry <= 1000))
        return cli_usage_error("mesh: --air-box %s: expected RX,RY with RX in [1, 1000], RY in (1, 1000]", s2);
      o.air_ratio[0] = rx;
      o.air_ratio[1] = ry;
      only2d = 1;
    } else if (a[0] == '-' && a[1]) return cli_usage_error("mesh: unknown or incomplete option %s", a);
    else if (!pattern_path) pattern_path = a;
    else return cli_usage_error("mesh: more than one pattern (%s, %s)", pattern_path, a);
  }
  if (!pattern_path) { fputs(cli_verb_usage("mesh"), stderr); return 1; }
  if (dim == 3) {
    if (msh || png || only2d)
      return cli_usage_error("mesh: --dim 3 takes --vtu, --order, --layers and --size (MM); -o, --plot and the 2D "
                             "options (air box, densities, quads) are for the 2D mesh");
    return mesh3d(pattern_path, vtu, o.order, layers3, size3);
  }
  if (size3 > 0) return cli_usage_error("mesh: --size is for --dim 3 (the 2D mesh takes --dof-density)");
  const char *inputs[] = {pattern_path, NULL};
  const cli_output outs[] = {{"-o", msh, CLI_OUT_MSH}, {"--vtu", vtu, CLI_OUT_VTU}, {"--plot", png, CLI_OUT_PICTURE}};
  MF_CALL_GOTO(cli_check_outputs(outs, 3, inputs));
  MF_CALL_GOTO(mf_pattern_read(pattern_path, &p));
  cli_progress pg;
  cli_progress_begin(&pg, "meshing pass (of at most)", quiet);
  if (pg.on) { o.progress = cli_progress_update; o.ctx = &pg; }
  err = mf_mesh_build(p, &o, &m, &info);
  cli_progress_end(&pg);
  MF_CALL_GOTO(err);
  MF_CALL_GOTO(mf_mesh_quality(m, &s));
  if (msh) MF_CALL_GOTO(mf_mesh_write_msh(m, msh));
  if (vtu) MF_CALL_GOTO(mf_mesh_write_vtu(m, vtu));
  if (png) {
    char title[200];
    snprintf(title, sizeof title, "%s: %s %s mesh", mf_pattern_name(p), s.order == 2 ? "quadratic" : "linear",
             o.quads ? "quadrilateral" : "triangle");
    double *md = NULL;
    int nmd = 0;
    MF_CALL_GOTO(mf_pattern_mag_dirs(p, &md, &nmd));
    const mf_supports *sup = mf_pattern_strip(p) ? mf_pattern_supports(p) : NULL;
    err = mf_mesh_plot(m, md, nmd, sup && (sup->clamp_end || sup->displace), title, png);
    mf_free(md);
    if (err) goto done;
  }
  {
    double rdef[2], ddef;
    mf_mesh_defaults(p, o.quads, &ddef, rdef);
    const char *et = s.n_quad ? (s.order == 2 ? (o.serendipity ? "Q8 quadrilaterals" : "Q2 (9-node) quadrilaterals") : "Q1 quadrilaterals")
                              : (s.order == 2 ? "P2 triangles" : "P1 triangles");
    printf("%s (%s): %s\n", mf_pattern_name(p), pattern_path, et);
    printf("  geometry     %d faces in the planar partition (CGAL, exact)", info.n_faces);
    if (!o.no_air)
      printf("; air box %.1f x %.1f mm (x %g, y %g of the strip)", (info.box[2] - info.box[0]) * 1e3,
             (info.box[3] - info.box[1]) * 1e3, o.air_ratio[0] > 0 ? o.air_ratio[0] : rdef[0],
             o.air_ratio[1] > 0 ? o.air_ratio[1] : rdef[1]);
    if (info.layers)
      printf("\n  sizes        structure %.3f mm (structured: %d layers through the thinnest part)", info.h_layer * 1e3,
             info.layers);
    else
      printf("\n  sizes        structure %.3f mm, magnetic interfaces %.3f mm, creases %.3f mm", info.h_structure * 1e3,
             info.h_structure * o.interface_factor * 1e3, info.h_structure * o.crease_factor * 1e3);
    if (!o.no_air) printf(", far air %.2f mm", info.h_far * 1e3);
    printf("\n  elements     %d (%d triangles, %d quadrilaterals)\n", s.n_tri + s.n_quad, s.n_tri, s.n_quad);
    printf("  nodes        %d (%d corner nodes); structure %d\n", s.n_nodes, s.n_corner_nodes, s.n_structure_nodes);
    printf("  density      %.2f nodes/mm^2 in the structure (target %g%s), %d pass%s\n", info.achieved_density,
           info.dof_density, o.dof_density > 0 ? "" : ", Table 3", info.passes, info.passes == 1 ? "" : "es");
    if (s.order == 2)
      printf("  DoFs         mechanics P2/P1 %ld (2 x %d P2 + %d P1, structure only), magnetics P2 %ld (all regions)\n",
             s.dofs_mechanics, s.n_structure_nodes, s.n_structure_corners, s.dofs_magnetics);
    else
      printf("  DoFs         mechanics P1 %ld (2 x %d, structure only), magnetics P1 %ld (all regions)\n", s.dofs_mechanics,
             s.n_structure_nodes, s.dofs_magnetics);
    printf("  quality      min %.3f, mean %.3f (%s), %d below 0.2; angles %.1f .. %.1f deg\n", s.q_min, s.q_mean,
           s.n_quad ? "scaled Jacobian / radius ratio" : "radius ratio 2r/R", s.n_bad, s.min_angle_deg, s.max_angle_deg);
    printf("  areas        structure %.4f mm^2, air %.2f mm^2\n", s.area_structure * 1e6, s.area_air * 1e6);
    print_groups(m);
    printf("  time         %.3f s\n", info.seconds);
    if (msh) printf("  wrote        %s\n", msh);
    if (vtu) printf("  wrote        %s\n", vtu);
    if (png) printf("  wrote        %s\n", png);
  }
done:
  mf_mesh_destroy(&m);
  mf_pattern_destroy(&p);
  return err ? cli_fail(err) : 0;
}
