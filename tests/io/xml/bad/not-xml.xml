this is not a pattern file, just some text
