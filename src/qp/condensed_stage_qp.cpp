// The condensed back-end with the dense products with A_k (the LMPC, and tests of any size).
#include "qp/condensed_stage_qp_impl.hpp"

namespace mavmpc {

template class CondensedStageQp<8, 3>;
template class CondensedStageQp<9, 3>;
template class CondensedStageQp<9, 3, 8>;

}  // namespace mavmpc
