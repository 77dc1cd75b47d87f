#include "engine/compute_pipeline.h"

#include <algorithm>

#include "engine/buffer.h"
#include "engine/context.h"
#include "engine/vk_error.h"

namespace ellitrack::engine {

ComputePipeline::ComputePipeline(const VulkanContext& context, std::span<const std::uint32_t> spirv,
                                 std::uint32_t num_buffers, std::uint32_t push_constant_bytes)
    : ComputePipeline(context, spirv,
                      std::vector<VkDescriptorType>(num_buffers, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER),
                      push_constant_bytes) {}

ComputePipeline::ComputePipeline(const VulkanContext& context, std::span<const std::uint32_t> spirv,
                                 std::span<const VkDescriptorType> binding_types, std::uint32_t push_constant_bytes,
                                 std::span<const std::uint32_t> specialization)
    : device_(context.device()),
      max_groups_x_(std::min<std::uint32_t>(context.properties().limits.maxComputeWorkGroupCount[0], 65535u)),
      types_(binding_types.begin(), binding_types.end()),
      push_bytes_(push_constant_bytes) {
  const auto num_buffers = static_cast<std::uint32_t>(types_.size());
  VkShaderModuleCreateInfo module_info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  module_info.codeSize = spirv.size_bytes();
  module_info.pCode = spirv.data();
  CheckVk(vkCreateShaderModule(device_, &module_info, nullptr, &module_), "vkCreateShaderModule");

  std::vector<VkDescriptorSetLayoutBinding> bindings(num_buffers);
  for (std::uint32_t i = 0; i < num_buffers; ++i) {
    bindings[i].binding = i;
    bindings[i].descriptorType = types_[i];
    bindings[i].descriptorCount = 1;
    bindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
  }
  VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  set_info.bindingCount = num_buffers;
  set_info.pBindings = bindings.data();
  CheckVk(vkCreateDescriptorSetLayout(device_, &set_info, nullptr, &set_layout_), "vkCreateDescriptorSetLayout");

  VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_constant_bytes};
  VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layout_info.setLayoutCount = 1;
  layout_info.pSetLayouts = &set_layout_;
  layout_info.pushConstantRangeCount = push_constant_bytes ? 1 : 0;
  layout_info.pPushConstantRanges = &range;
  CheckVk(vkCreatePipelineLayout(device_, &layout_info, nullptr, &layout_), "vkCreatePipelineLayout");

  std::vector<VkSpecializationMapEntry> entries;
  for (std::uint32_t i = 0; i < specialization.size(); ++i)
    entries.push_back({i, static_cast<std::uint32_t>(i * sizeof(std::uint32_t)), sizeof(std::uint32_t)});
  VkSpecializationInfo spec_info{static_cast<std::uint32_t>(entries.size()), entries.data(),
                                 specialization.size_bytes(), specialization.data()};
  VkComputePipelineCreateInfo pipe_info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  if (!specialization.empty()) pipe_info.stage.pSpecializationInfo = &spec_info;
  pipe_info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  pipe_info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  pipe_info.stage.module = module_;
  pipe_info.stage.pName = "main";
  pipe_info.layout = layout_;
  CheckVk(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &pipe_info, nullptr, &pipeline_),
          "vkCreateComputePipelines");

  std::vector<VkDescriptorPoolSize> pool_sizes;
  for (VkDescriptorType type : types_) {
    auto it = std::find_if(pool_sizes.begin(), pool_sizes.end(), [&](const auto& p) { return p.type == type; });
    if (it == pool_sizes.end())
      pool_sizes.push_back({type, 1});
    else
      ++it->descriptorCount;
  }
  VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pool_info.maxSets = 1;
  pool_info.poolSizeCount = static_cast<std::uint32_t>(pool_sizes.size());
  pool_info.pPoolSizes = pool_sizes.data();
  CheckVk(vkCreateDescriptorPool(device_, &pool_info, nullptr, &pool_), "vkCreateDescriptorPool");
  VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  alloc.descriptorPool = pool_;
  alloc.descriptorSetCount = 1;
  alloc.pSetLayouts = &set_layout_;
  CheckVk(vkAllocateDescriptorSets(device_, &alloc, &set_), "vkAllocateDescriptorSets");
}

ComputePipeline::~ComputePipeline() {
  if (pool_) vkDestroyDescriptorPool(device_, pool_, nullptr);
  if (pipeline_) vkDestroyPipeline(device_, pipeline_, nullptr);
  if (layout_) vkDestroyPipelineLayout(device_, layout_, nullptr);
  if (set_layout_) vkDestroyDescriptorSetLayout(device_, set_layout_, nullptr);
  if (module_) vkDestroyShaderModule(device_, module_, nullptr);
}

void ComputePipeline::Bind(std::span<Buffer* const> buffers) {
  const auto n = static_cast<std::uint32_t>(types_.size());
  if (buffers.size() != n)
    throw VulkanError("ComputePipeline::Bind: wrong number of buffers");
  std::vector<VkDescriptorBufferInfo> infos(n);
  std::vector<VkBufferView> views(n);
  std::vector<VkWriteDescriptorSet> writes(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    infos[i] = {buffers[i]->handle(), 0, VK_WHOLE_SIZE};
    writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[i].dstSet = set_;
    writes[i].dstBinding = i;
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = types_[i];
    if (types_[i] == VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER) {
      views[i] = buffers[i]->TexelView();
      writes[i].pTexelBufferView = &views[i];
    } else {
      writes[i].pBufferInfo = &infos[i];
    }
  }
  vkUpdateDescriptorSets(device_, n, writes.data(), 0, nullptr);
}

void ComputePipeline::Dispatch(VkCommandBuffer cmd, std::uint32_t groups, const void* push_constants) const {
  if (groups == 0) return;
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set_,
                          0, nullptr);
  if (push_bytes_) vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes_, push_constants);
  const std::uint32_t x = std::min(groups, max_groups_x_);
  const std::uint32_t y = (groups + x - 1) / x;
  vkCmdDispatch(cmd, x, y, 1);
}

void ComputeBarrier(VkCommandBuffer cmd) {
  VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  barrier.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &barrier, 0,
                       nullptr, 0, nullptr);
}

}  // namespace ellitrack::engine
