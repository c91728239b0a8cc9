# End-to-end tests of motionlab-cli are registered here.
