// Where a sweep's trials run: forked worker processes or threads of this process (sweep.h).
#pragma once

namespace selfright::app {

enum class Workers { kProcesses, kThreads };

}  // namespace selfright::app
