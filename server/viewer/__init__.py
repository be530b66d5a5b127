"""The 3D viewer: a viser server on the loopback interface, reached through the public port."""
