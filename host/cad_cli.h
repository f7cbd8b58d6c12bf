/*
 * cad_cli.h — the CAD converters' command lines, entered from their
 * subcommands when the converter option is present:
 *   weldtrack robot --from-urdf F --base LINK --tip LINK [--tool x,y,z,rx,ry,rz]
 *       prints the robot file (host/urdf.h), checked by the robot-file parser;
 *   weldtrack seam --from-dxf F.dxf [--entity NAME] [--step M]
 *       prints the points CSV of the seam drawn in F.dxf (scripts/dxf_points.py).
 * Exit 0; 2 bad usage or a bad file (the reason on stderr).
 */
#ifndef WT_HOST_CAD_CLI_H
#define WT_HOST_CAD_CLI_H

/* 1 if argv[1 … argc−1] holds the option `opt` (or `opt=…`). */
int cad_has_opt(int argc, char **argv, const char *opt);

int cmd_robot_from_urdf(int argc, char **argv);
int cmd_seam_from_dxf(int argc, char **argv);

#endif
