# firmware/image: filled in by its owner
