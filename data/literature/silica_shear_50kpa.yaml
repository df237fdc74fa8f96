# Series of Lim & Wang (2005), Fig. 1b: metadata only. The paper prints no data points;
# fill `points:` (or drop silica_shear_50kpa.csv beside this file) once the source figure is digitised.
# See README.md in this folder.
id: silica_shear_50kpa
material: porous silica catalyst carrier beads
size: "2.0-2.36 mm"  # particle size as the paper states it
system: annular shear cell
condition:
  quantity: normal stress
  value: 50
  units: "kPa"
source:
  citation: "Ghadiri, M.; Ning, Z.; Kenter, S. J.; Puik, E. Attrition of granular solids in a shear cell. Chem. Eng. Sci. 2000, 55, 5445-5456."
  reference_number: 8  # its number in the reference list of Lim & Wang (2005)
lim_wang_2005:
  figure: "1b"
  marker: "D"  # matplotlib marker for the paper's symbol
  reported_D: 1.77e-04  # from the caption of Fig. 1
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
  stop: 300
  units: s
  chosen_by: this project (the paper does not state the time axes of its figures)
  reason: >-
    One window for every series of Fig. 1b: long enough for the fastest series of the
    panel (D = 3.67e-03 1/s) to reach D t = 1.10, where W' is at its plateau 1/2,
    so that the panel shows the whole rise. Used only to draw the reported curve while
    the series has no digitised points.
points: null  # file name of the digitised CSV in this folder, e.g. silica_shear_50kpa.csv
notes: "The paper's symbol is a diamond."
