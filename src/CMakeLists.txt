# Placeholder until the runtime library lands: the runtime helper replaces this file.
