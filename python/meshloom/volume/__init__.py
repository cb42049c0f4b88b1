"""Volume meshes for vascular CFD: layered anisotropic tetrahedra, prism boundary layers with a
tetrahedral core and element quality (chapter 7.4.2-7.4.4). Not built yet: this package is where
that work lands (issue 17), one module per algorithm, named as its C++ header."""
