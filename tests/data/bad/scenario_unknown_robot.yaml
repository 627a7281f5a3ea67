# expect: line=3 field=robot message=robot manifest
name: lost
robot: ../nowhere/manifest.yaml
