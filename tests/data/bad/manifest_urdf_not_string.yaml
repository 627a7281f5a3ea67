# expect: line=3 field=robot.urdf message=expected a string, found a map
robot:
  urdf: {file: x.urdf}
  name: bad
