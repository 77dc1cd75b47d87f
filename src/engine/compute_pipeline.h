// A compute pipeline built from embedded SPIR-V whose descriptor set 0 holds
// one buffer per binding 0..n-1 (storage, uniform or uniform texel, as `binding_types`
// says), plus an optional push-constant block. Owns its shader module, layouts, pipeline,
// descriptor pool and one descriptor set (RAII, not copyable).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan.h>

namespace ellitrack::engine {

class Buffer;
class VulkanContext;

class ComputePipeline {
 public:
  // `specialization[i]` is the value of the shader's uint `constant_id = i`.
  ComputePipeline(const VulkanContext& context, std::span<const std::uint32_t> spirv,
                  std::span<const VkDescriptorType> binding_types, std::uint32_t push_constant_bytes,
                  std::span<const std::uint32_t> specialization = {});
  // All bindings storage buffers.
  ComputePipeline(const VulkanContext& context, std::span<const std::uint32_t> spirv, std::uint32_t num_buffers,
                  std::uint32_t push_constant_bytes);
  ~ComputePipeline();
  ComputePipeline(const ComputePipeline&) = delete;
  ComputePipeline& operator=(const ComputePipeline&) = delete;

  // Points bindings 0..n-1 at `buffers` (whole buffers). Call between
  // submissions only (the set is not double-buffered).
  // Uniform texel buffer bindings use the buffer's TexelView().
  void Bind(std::span<Buffer* const> buffers);

  // Records bind + push constants + a dispatch of `groups` workgroups laid out
  // as x = min(groups, max_x), y = ceil(groups / x); shaders rebuild the
  // linear workgroup index as gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x
  // and return when it is >= the count they are given.
  void Dispatch(VkCommandBuffer cmd, std::uint32_t groups, const void* push_constants) const;

 private:
  VkDevice device_;
  std::uint32_t max_groups_x_;
  std::vector<VkDescriptorType> types_;
  std::uint32_t push_bytes_;
  VkShaderModule module_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
};

// A compute-to-compute and compute-to-host memory barrier.
void ComputeBarrier(VkCommandBuffer cmd);

}  // namespace ellitrack::engine
