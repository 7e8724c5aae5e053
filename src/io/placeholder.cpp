// The io layer (spec and result formats) is built here; see include/safeset/io/.
