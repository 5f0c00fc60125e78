# SBC on surface 1 with one raised-cosine bump (2 mm wide, 40 mm along the travel) of growing height:
# from below the direct detection threshold to clearly felt. Each grid value is the whole defects list.
name: surface_defect_height
description: "SBC: surface 1 with a bump of growing height"
base: ../surfaces/surface1.yaml
set: {duration: 14}
grid:
  surface.defects:
    - [{kind: bump, position: 40.0e-3, width: 2.0e-3, height: 2.0e-6}]
    - [{kind: bump, position: 40.0e-3, width: 2.0e-3, height: 5.0e-6}]
    - [{kind: bump, position: 40.0e-3, width: 2.0e-3, height: 10.0e-6}]
    - [{kind: bump, position: 40.0e-3, width: 2.0e-3, height: 20.0e-6}]
