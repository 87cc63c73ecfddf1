namespace hopperflow::analysis {}
