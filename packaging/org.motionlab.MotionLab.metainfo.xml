<?xml version="1.0" encoding="UTF-8"?>
<!-- AppStream metadata for software centres (appstreamcli validate checks it). -->
<component type="desktop-application">
  <id>org.motionlab.MotionLab</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>LicenseRef-proprietary</project_license>
  <name>MotionLab</name>
  <summary>Learn, inspect and author human motion</summary>
  <description>
    <p>
      MotionLab learns models of human motion from motion capture and lets you inspect and
      author with them: Gaussian-process latent variable models (GP-LVM, Bayesian GP-LVM and
      VGPDS) and conditional restricted Boltzmann machines.
    </p>
    <ul>
      <li>Opens Biovision (BVH) and Acclaim (ASF/AMC) motion capture and CSV tables</li>
      <li>Trains the models on the bundled CMU subject-35 walks and jogs</li>
      <li>Reconstructs missing joints, samples new motion and shows the latent space</li>
      <li>Converts between BVH and ASF/AMC preserving every joint position</li>
    </ul>
  </description>
  <launchable type="desktop-id">org.motionlab.MotionLab.desktop</launchable>
  <provides>
    <binary>motionlab</binary>
    <binary>motionlab-cli</binary>
    <mediatype>application/x-bvh</mediatype>
    <mediatype>application/x-acclaim-asf</mediatype>
    <mediatype>application/x-acclaim-amc</mediatype>
    <mediatype>application/x-motionlab-gp-model</mediatype>
  </provides>
  <categories>
    <category>Science</category>
    <category>DataVisualization</category>
  </categories>
  <developer_name>MotionLab developers</developer_name>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-18"/>
  </releases>
</component>
