%YAML:1.3
   dt: d
   %YAML:1.0
0
-ML:1.0

image_width: 3000000000.0
image_height:ix: !!opencv-max
   rows: 3
   cols: 3
   dt: d
   %YAML:1.0

image_width: 3000000data: [ 3.0500000000000000e+01, 0., 1.5800001, 0.,
       3.99=8e+01, 10001, 0., 0., 1. ]000.0
disto
imrtage_ion_coehfficientseight: t: see:d
