# Series of Lim & Wang (2005), Fig. 1a: metadata only. The paper prints no data points;
# fill `points:` (or drop molecular_sieve_shear_41kpa.csv beside this file) once the source figure is digitised.
# See README.md in this folder.
id: molecular_sieve_shear_41kpa
material: molecular sieve beads
size: null  # particle size as the paper states it
system: annular shear cell
condition:
  quantity: normal stress
  value: 41
  units: "kPa"
source:
  citation: "Paramanathan, B. K.; Bridgwater, J. Attrition of solids II: Material behaviour and kinetics of attrition. Chem. Eng. Sci. 1983, 38, 207-224."
  reference_number: 1  # its number in the reference list of Lim & Wang (2005)
lim_wang_2005:
  figure: "1a"
  marker: "^"  # matplotlib marker for the paper's symbol
  reported_D: 2.36e-05  # from the caption of Fig. 1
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
  stop: 4
  units: h
  chosen_by: this project (the paper does not state the time axes of its figures)
  reason: >-
    One window for every series of Fig. 1a: long enough for the fastest series of the
    panel (D = 6.82e-05 1/s) to reach D t = 0.98, where W' is at its plateau 1/2,
    so that the panel shows the whole rise. Used only to draw the reported curve while
    the series has no digitised points.
points: null  # file name of the digitised CSV in this folder, e.g. molecular_sieve_shear_41kpa.csv
notes: "Lim & Wang (2005) do not state the bead size."
