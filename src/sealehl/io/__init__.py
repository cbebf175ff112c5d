"""Files in and out: the one table (CSV) reader of input files, and the writers of a run.

- :mod:`sealehl.io.tables` — every numeric input table (motion, PSD, profiles, test data);
- :mod:`sealehl.io.netcdf` — ``results.nc`` written and read back (:func:`load_results`), and
  the NetCDF probe of an output folder;
- :mod:`sealehl.io.timeseries_csv` — ``timeseries.csv``;
- :mod:`sealehl.io.vtu` — the VTU series of the deformed seal for ParaView;
- :mod:`sealehl.io.results_folder` — all of a run's outputs into a folder, atomically.

The modules are imported by name (``from sealehl.io.tables import read_table``): this package
imports none of them, so reading a table does not import xarray or the mesh code.
"""
