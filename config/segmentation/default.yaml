method: consistent
