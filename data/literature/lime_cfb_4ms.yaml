# Series of Lim & Wang (2005), Fig. 2b: metadata only. The paper prints no data points;
# fill `points:` (or drop lime_cfb_4ms.csv beside this file) once the source figure is digitised.
# See README.md in this folder.
id: lime_cfb_4ms
material: lime sorbent
size: "1764 um"  # particle size as the paper states it
system: circulating fluidized bed
condition:
  quantity: gas velocity
  value: 4
  units: "m/s"
source:
  citation: "Cook, J. L.; Khang, S. J.; Lee, S. K.; Keener, T. C. Attrition and changes in particle size distribution of lime sorbents in a circulating fluidized bed absorber. Powder Technol. 1996, 89, 1-8."
  reference_number: 3  # its number in the reference list of Lim & Wang (2005)
lim_wang_2005:
  figure: "2b"
  marker: "^"  # matplotlib marker for the paper's symbol
  reported_D: 1.11e-05  # from the caption of Fig. 2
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
  stop: 25
  units: h
  chosen_by: this project (the paper does not state the time axes of its figures)
  reason: >-
    One window for every series of Fig. 2b: long enough for the fastest series of the
    panel (D = 1.11e-05 1/s) to reach D t = 1.00, where W' is at its plateau 1/2,
    so that the panel shows the whole rise. Used only to draw the reported curve while
    the series has no digitised points.
points: null  # file name of the digitised CSV in this folder, e.g. lime_cfb_4ms.csv
notes: "The paper prints '1764 m'; the micro sign is lost, 1764 um is meant."
