<?xml version="1.0" encoding="UTF-8"?>
<!-- The file types MotionLab opens that shared-mime-info does not define: motion capture in
     Biovision (.bvh) and Acclaim (.asf skeleton, .amc motion) form, and saved GP models.
     *.asf is also Microsoft's Advanced Systems Format (video/x-ms-asf): the Acclaim type is
     recognised by its ':version' / ':name' header instead of the extension alone. -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-bvh">
    <comment>Biovision motion capture</comment>
    <sub-class-of type="text/plain"/>
    <glob pattern="*.bvh"/>
    <magic priority="60">
      <match type="string" value="HIERARCHY" offset="0:64"/>
    </magic>
  </mime-type>
  <mime-type type="application/x-acclaim-asf">
    <comment>Acclaim skeleton</comment>
    <sub-class-of type="text/plain"/>
    <glob pattern="*.asf" weight="40"/>
    <magic priority="70">
      <match type="string" value=":version" offset="0:1024"/>
      <match type="string" value=":bonedata" offset="0:4096"/>
    </magic>
  </mime-type>
  <mime-type type="application/x-acclaim-amc">
    <comment>Acclaim motion capture</comment>
    <sub-class-of type="text/plain"/>
    <glob pattern="*.amc"/>
  </mime-type>
  <mime-type type="application/x-motionlab-gp-model">
    <comment>MotionLab GP model</comment>
    <sub-class-of type="text/plain"/>
    <glob pattern="*.model" weight="40"/>
    <magic priority="80">
      <match type="string" value="motionlab-gp-model" offset="0"/>
    </magic>
  </mime-type>
</mime-info>
