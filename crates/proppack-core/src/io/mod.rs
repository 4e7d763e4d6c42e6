//! File formats: CSV, VTK PolyData, LAMMPS data, extended XYZ.
