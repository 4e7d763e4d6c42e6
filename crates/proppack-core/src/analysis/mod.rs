//! Pack analysis: porosity, profiles, contacts, voxel images, permeability.
