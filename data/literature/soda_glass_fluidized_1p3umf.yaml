# Series of Lim & Wang (2005), Fig. 2a: metadata only. The paper prints no data points;
# fill `points:` (or drop soda_glass_fluidized_1p3umf.csv beside this file) once the source figure is digitised.
# See README.md in this folder.
id: soda_glass_fluidized_1p3umf
material: agglomerates of 63-90 um soda glass beads
size: "2 mm"  # particle size as the paper states it
system: gas-fluidized bed
condition:
  quantity: U/Umf
  value: 1.3
  units: "1"
source:
  citation: "Ayazi Shamlou, P.; Liu, Z.; Yates, J. G. Hydrodynamic influences on particle breakage in fluidized beds. Chem. Eng. Sci. 1990, 45, 809-817."
  reference_number: 2  # its number in the reference list of Lim & Wang (2005)
lim_wang_2005:
  figure: "2a"
  marker: "s"  # matplotlib marker for the paper's symbol
  reported_D: 3.46e-06  # from the caption of Fig. 2
  reported_D_units: 1/s
axes:
  time_units: s  # units of the time axis of the digitised CSV
  fraction_units: "1"  # "1" for a fraction, "%" for weight per cent
  origin: >-
    Assumed by this project: the paper gives D in 1/s and states no axis units, so the time
    axis is taken to be in seconds and the attrited fraction to be a fraction. Set these to
    the axes of the figure you digitise.
window:
  start: 0
  stop: 80
  units: h
  chosen_by: this project (the paper does not state the time axes of its figures)
  reason: >-
    One window for every series of Fig. 2a: long enough for the fastest series of the
    panel (D = 3.46e-06 1/s) to reach D t = 1.00, where W' is at its plateau 1/2,
    so that the panel shows the whole rise. Used only to draw the reported curve while
    the series has no digitised points.
points: null  # file name of the digitised CSV in this folder, e.g. soda_glass_fluidized_1p3umf.csv
